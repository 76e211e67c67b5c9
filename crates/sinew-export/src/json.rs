//! The `sinew-animation` keyframe JSON (docs/export.md; schema in
//! docs/sinew-animation.schema.json): small, stable, versioned.

use serde::Serialize;

use crate::error::ExportError;
use crate::record::{ActuatorFrame, Animation};

/// The `format` field.
pub const FORMAT: &str = "sinew-animation";
/// The `version` field; a change that breaks readers raises it.
pub const VERSION: u32 = 1;

#[derive(Serialize)]
struct Track<'a> {
    name: &'a str,
    x: &'a [f64],
    y: &'a [f64],
}

#[derive(Serialize)]
struct Bone<'a> {
    name: &'a str,
    particles: [usize; 2],
    length: f64,
    x: &'a [f64],
    y: &'a [f64],
    angle: &'a [f64],
}

#[derive(Serialize)]
struct Root<'a> {
    x: &'a [f64],
    y: &'a [f64],
}

#[derive(Serialize)]
struct Document<'a> {
    format: &'static str,
    version: u32,
    creature: &'a str,
    fps: u32,
    physics_hz: u32,
    duration: f64,
    in_place: bool,
    times: &'a [f64],
    steps: &'a [u64],
    root: Root<'a>,
    particles: Vec<Track<'a>>,
    bones: Vec<Bone<'a>>,
    actuators: &'a [ActuatorFrame],
    cycle: Option<&'a crate::cycle::Cycle>,
    measures: &'a sinew_core::Motion,
}

impl Serialize for ActuatorFrame {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("ActuatorFrame", 4)?;
        st.serialize_field("time", &self.time)?;
        st.serialize_field("springs", &self.springs)?;
        st.serialize_field("torsion_springs", &self.torsion_springs)?;
        st.serialize_field("claws", &self.claws)?;
        st.end()
    }
}

/// The animation as `sinew-animation` JSON: compact (one line, then a
/// newline), since its arrays hold a number per keyframe; any JSON tool
/// pretty-prints it.
///
/// # Errors
/// [`ExportError::Encode`] if a value cannot be encoded (a non-finite number).
pub fn to_json(a: &Animation) -> Result<String, ExportError> {
    let doc = Document {
        format: FORMAT,
        version: VERSION,
        creature: &a.creature,
        fps: a.fps,
        physics_hz: a.physics_hz,
        duration: a.duration(),
        in_place: a.in_place,
        times: &a.times,
        steps: &a.steps,
        root: Root {
            x: &a.root_x,
            y: &a.root_y,
        },
        particles: a
            .particles
            .iter()
            .map(|p| Track {
                name: &p.name,
                x: &p.x,
                y: &p.y,
            })
            .collect(),
        bones: a
            .bones
            .iter()
            .map(|b| Bone {
                name: &b.name,
                particles: b.particles,
                length: b.length,
                x: &b.x,
                y: &b.y,
                angle: &b.angle,
            })
            .collect(),
        actuators: &a.actuators,
        cycle: a.cycle.as_ref(),
        measures: &a.motion,
    };
    serde_json::to_string(&doc)
        .map(|s| s + "\n")
        .map_err(|e| ExportError::Encode(e.to_string()))
}
