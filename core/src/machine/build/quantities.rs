//! What a built machine reports: every quantity (pressures of the non-tank
//! nodes in bar, node displacements in mm, every element output in its
//! display unit), the sensors that compare quantities with telemetry
//! channels, and the weld hot spots.

use super::super::hot_spot::hot_spots;
use super::super::sensor::{Sensor, sensors};
use super::context::BuildContext;
use super::ids::unique;
use super::options::CylinderModel;
use super::{PressureNode, Quantity, QuantitySource, StructuralNode};
use crate::model::Model;
use crate::stress::HotSpot;

/// Quantities, sensors and hot spots (the last two only for the machine as
/// described, not for its equivalent-rod structure).
pub(super) fn build_reports(ctx: &mut BuildContext) -> (Vec<Quantity>, Vec<Sensor>, Vec<HotSpot>) {
    let d = ctx.d;
    let full = ctx.options.cylinders == CylinderModel::Hydraulic;
    let (sensor_specs, hot_spot_specs) = if full {
        (&d.sensors[..], &d.hot_spots[..])
    } else {
        (&[][..], &[][..])
    };
    unique(&mut ctx.faults, "sensors", sensor_specs.iter().map(|s| s.id.as_str()));
    unique(
        &mut ctx.faults,
        "hot_spots",
        hot_spot_specs.iter().map(|h| h.id.as_str()),
    );
    let spots = if full {
        hot_spots(d, &ctx.model, &mut ctx.faults)
    } else {
        Vec::new()
    };
    let quantities = quantities(&ctx.model, &ctx.pressure_nodes, &ctx.structural_nodes);
    let sensors = sensors(sensor_specs, &quantities, &mut ctx.faults);
    (quantities, sensors, spots)
}

/// Display unit for an SI unit name given by an element output.
fn display_unit(si: &str) -> (String, f64) {
    match si {
        "Pa" => ("bar".into(), 1e-5),
        "m3/s" | "m^3/s" => ("lpm".into(), 60_000.0),
        "m" => ("mm".into(), 1e3),
        "m/s" => ("mm_s".into(), 1e3),
        "m3" | "m^3" => ("l".into(), 1e3),
        "N" => ("n".into(), 1.0),
        "N m" | "Nm" => ("n_m".into(), 1.0),
        "rad" => ("deg".into(), 180.0 / std::f64::consts::PI),
        "1" | "" => ("frac".into(), 1.0),
        other => (other.to_ascii_lowercase().replace([' ', '/', '^'], "_"), 1.0),
    }
}

/// Every reportable quantity: pressures of the non-tank nodes, displacements
/// of structural nodes, and every element output.
fn quantities(model: &Model, pressure: &[PressureNode], nodes: &[StructuralNode]) -> Vec<Quantity> {
    let mut q = Vec::new();
    for p in pressure.iter().filter(|p| !p.tank) {
        q.push(Quantity {
            name: format!("p_{}_bar", p.id),
            scale: 1e-5,
            source: QuantitySource::Unknown(p.unknown),
        });
    }
    for n in nodes {
        for (k, axis) in ["ux", "uy", "uz"].iter().enumerate() {
            q.push(Quantity {
                name: format!("{}_{axis}_mm", n.id),
                scale: 1e3,
                source: QuantitySource::Unknown(n.dofs.translation[k]),
            });
        }
    }
    for (e, el) in model.elements().iter().enumerate() {
        for (index, spec) in el.output_specs().iter().enumerate() {
            let (suffix, scale) = display_unit(spec.unit);
            q.push(Quantity {
                name: format!("{}_{}_{suffix}", el.name(), spec.name),
                scale,
                source: QuantitySource::ElementOutput { element: e, index },
            });
        }
    }
    q
}
