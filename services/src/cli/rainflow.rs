//! `hydrotwin rainflow`: the cycles of a stress history in counting order.

use std::io::{self, BufWriter, Write};

use clap::Args;
use hydrotwin_core::fatigue::{Cycle, RainflowCounter, Reversal};

use super::Format;
use super::input::HistoryArgs;

#[derive(Debug, Args)]
pub struct RainflowArgs {
    #[command(flatten)]
    pub history: HistoryArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    pub format: Format,
}

/// Bytes written to stdout at a time.
const OUTPUT_BUFFER_BYTES: usize = 1 << 16;

/// Counts the history and writes the cycles as they close, so memory does
/// not grow with the output. The JSON output:
/// `{"cycles":[...],"residue":[...]}`, every cycle in ASTM E1049-85 counting
/// order (those closed during the history, those its last point closes,
/// then the residue's half cycles), and the residue: the reversals left
/// unmatched at the end. The input is read whole first (8 bytes a sample),
/// so bad input stops the command before anything is written.
pub fn run(args: &RainflowArgs) -> anyhow::Result<String> {
    let samples = args.history.read_mpa()?;
    let mut out = BufWriter::with_capacity(OUTPUT_BUFFER_BYTES, io::stdout().lock());
    let written = write_cycles(args, &samples, &mut out).and_then(|()| Ok(out.flush()?));
    match written {
        // a closed pipe (`| head`) is not an error of the command
        Err(e)
            if e.downcast_ref::<io::Error>()
                .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe) =>
        {
            Ok(String::new())
        }
        // the last line's newline comes with the (empty) returned text
        other => other.map(|()| String::new()),
    }
}

/// Counts `samples` as `args` say and writes the result to `out` (without a
/// final newline).
pub fn write_cycles(args: &RainflowArgs, samples: &[f64], out: &mut impl Write) -> anyhow::Result<()> {
    let mut counter = RainflowCounter::new(args.history.hysteresis)?;
    let mut cycles = Vec::new();
    let mut sink = CycleSink::start(args.format, out)?;
    for chunk in samples.chunks(args.history.chunk()) {
        counter.feed_transactional(chunk, &mut cycles)?;
        for c in cycles.drain(..) {
            sink.cycle(&c)?;
        }
    }
    let residue = counter.residue_cycles(&mut cycles);
    for c in cycles.drain(..) {
        sink.cycle(&c)?;
    }
    sink.finish(&residue)
}

/// Where cycles go, one at a time, in the chosen format.
struct CycleSink<'w, W: Write> {
    format: Format,
    out: &'w mut W,
    written: usize,
    total: f64,
}

impl<'w, W: Write> CycleSink<'w, W> {
    fn start(format: Format, out: &'w mut W) -> anyhow::Result<Self> {
        match format {
            Format::Json => out.write_all(b"{\"cycles\":[")?,
            Format::Table => writeln!(
                out,
                "{:>12} {:>12} {:>6} {:>10} {:>10}",
                "range_mpa", "mean_mpa", "count", "start", "end"
            )?,
        }
        Ok(CycleSink {
            format,
            out,
            written: 0,
            total: 0.0,
        })
    }

    fn cycle(&mut self, c: &Cycle) -> anyhow::Result<()> {
        match self.format {
            Format::Json => {
                if self.written > 0 {
                    self.out.write_all(b",")?;
                }
                serde_json::to_writer(&mut *self.out, c)?;
            }
            Format::Table => writeln!(
                self.out,
                "{:>12.4} {:>12.4} {:>6.1} {:>10} {:>10}",
                c.range, c.mean, c.count, c.start, c.end
            )?,
        }
        self.written += 1;
        self.total += c.count;
        Ok(())
    }

    fn finish(self, residue: &[Reversal]) -> anyhow::Result<()> {
        match self.format {
            Format::Json => {
                self.out.write_all(b"],\"residue\":")?;
                serde_json::to_writer(&mut *self.out, residue)?;
                self.out.write_all(b"}")?;
            }
            Format::Table => {
                writeln!(self.out, "total cycles {}", self.total)?;
                let residue: Vec<String> = residue.iter().map(|r| format!("{}@{}", r.value, r.index)).collect();
                write!(self.out, "residue (value@index) {}", residue.join(" "))?;
            }
        }
        Ok(())
    }
}
