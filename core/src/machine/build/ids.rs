//! Ids of a description: each list's ids are unique and non-empty;
//! structural elements, hydraulic components, cylinders, limit switches and
//! payloads share one name space (they are all model elements).

use std::collections::HashSet;

use super::super::fault::Faults;
use super::context::BuildContext;

/// Records a fault for every empty or repeated id of `list`.
pub(super) fn unique<'a>(faults: &mut Faults, list: &str, ids: impl Iterator<Item = &'a str>) {
    let mut seen = HashSet::new();
    for (i, id) in ids.enumerate() {
        if id.is_empty() {
            faults.push(format!("{list}[{i}]"), "id is empty");
        } else if !seen.insert(id) {
            faults.push(
                format!("{list}[{i}] ({id})"),
                format!("id \"{id}\" is used twice in {list}"),
            );
        }
    }
}

/// Checks the ids of every list that the build stages resolve against.
pub(super) fn check_ids(ctx: &mut BuildContext) {
    let d = ctx.d;
    let f = &mut ctx.faults;
    unique(f, "inputs", d.inputs.iter().map(|i| i.id.as_str()));
    unique(f, "structure.nodes", d.structure.nodes.iter().map(|n| n.id.as_str()));
    unique(
        f,
        "structure.materials",
        d.structure.materials.iter().map(|m| m.id.as_str()),
    );
    unique(
        f,
        "structure.sections",
        d.structure.sections.iter().map(|s| s.id.as_str()),
    );
    unique(f, "hydraulics.nodes", d.hydraulics.nodes.iter().map(|n| n.id.as_str()));
    let names = d
        .structure
        .elements
        .iter()
        .map(|e| e.id())
        .chain(d.hydraulics.components.iter().map(|c| c.id()))
        .chain(d.cylinders.iter().map(|c| c.id.as_str()))
        .chain(d.limit_switches.iter().map(|l| l.id.as_str()))
        .chain(d.payloads.iter().map(|p| p.id.as_str()));
    unique(f, "elements and components", names);
}
