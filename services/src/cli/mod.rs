//! The `hydrotwin` command line: one file per subcommand.

mod calibrate;
mod damage;
mod equilibrium;
mod field_telemetry;
mod input;
mod keys;
mod machine_arg;
mod machines;
mod mode_recording;
mod modes;
mod progress;
mod rainflow;
mod serve;
mod simulate;
mod statics;

use clap::{Parser, Subcommand, ValueEnum};

pub use calibrate::CalibrateArgs;
pub use damage::DamageArgs;
pub use field_telemetry::FieldTelemetryArgs;
pub use keys::KeysCommand;
pub use machines::MachineCommand;
pub use modes::ModesArgs;
pub use rainflow::RainflowArgs;
pub use serve::ServeArgs;
pub use simulate::SimulateArgs;
pub use statics::StaticsArgs;

/// Hydrotwin: digital twin of hydraulically driven flexible machines.
#[derive(Debug, Parser)]
#[command(name = "hydrotwin", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Rainflow-count a stress history (ASTM E1049-85).
    Rainflow(RainflowArgs),
    /// Fatigue damage of a stress history against an S-N curve (Palmgren-Miner).
    Damage(Box<DamageArgs>),
    /// Simulate a machine over its scenario or recorded signals; write a CSV of its outputs.
    Simulate(SimulateArgs),
    /// Static equilibrium of a machine: node positions, element outputs, pressures (JSON).
    Statics(StaticsArgs),
    /// Natural frequencies, damping ratios and mode shapes of a machine linearised at equilibrium (JSON; --rrd for a Rerun recording of the shapes).
    Modes(ModesArgs),
    /// Calibrate a machine file's parameters (friction, bulk modulus, losses, sensor offsets) to telemetry.
    Calibrate(Box<CalibrateArgs>),
    /// Run a truth variant of a machine (a recipe) and write the telemetry its logger records.
    FieldTelemetry(FieldTelemetryArgs),
    /// List the built-in machines.
    Machines,
    /// Show a built-in machine's file, or the schema of machine files.
    #[command(subcommand)]
    Machine(MachineCommand),
    /// Manage API keys of the service.
    #[command(subcommand)]
    Keys(KeysCommand),
    /// Run the HTTP service (until SIGTERM or ctrl-c).
    Serve(ServeArgs),
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Json,
    Table,
}

/// Runs the command and returns what to print on stdout.
pub fn run(cli: Cli) -> anyhow::Result<String> {
    match cli.command {
        Command::Rainflow(args) => rainflow::run(&args),
        Command::Damage(args) => damage::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Statics(args) => statics::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::FieldTelemetry(args) => field_telemetry::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Machines => Ok(machines::list()),
        Command::Machine(command) => machines::run(&command),
        Command::Keys(command) => keys::run(&command),
        Command::Serve(args) => serve::run(&args),
    }
}
