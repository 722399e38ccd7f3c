//! The one interface of every spec kind a description lists: where it is
//! (for fault messages) and how it adds itself to the model.

use super::context::BuildContext;

/// A spec kind of a machine description that builds its part of the model.
pub(in crate::machine) trait BuildSpec {
    /// The list it sits in, as written in files (`cylinders`, `structure.elements`).
    const LIST: &'static str;

    /// Its id.
    fn spec_id(&self) -> &str;

    /// Where entry `index` of the list is, as fault messages name it.
    fn location(&self, index: usize) -> String {
        format!("{}[{index}] ({})", Self::LIST, self.spec_id())
    }

    /// Resolves its references, converts to SI and adds its unknowns and
    /// elements; every fault goes to `ctx.faults` at `location`.
    fn build(&self, ctx: &mut BuildContext, location: &str);
}

/// Builds every spec of a list, in list order.
pub(in crate::machine) fn build_all<S: BuildSpec>(ctx: &mut BuildContext, specs: &[S]) {
    for (i, spec) in specs.iter().enumerate() {
        let location = spec.location(i);
        spec.build(ctx, &location);
    }
}
