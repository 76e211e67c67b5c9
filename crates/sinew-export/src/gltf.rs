//! glTF 2.0: one node per bone (a rigid 2-D limb in the z = 0 plane: a
//! translation and a rotation about z per keyframe, LINEAR samplers), a
//! box mesh per bone so that it shows in a viewer, optionally one node per
//! particle, all under a root node named after the creature. With a cycle
//! (and not in place), the root node carries the root motion as its own
//! translation track.
//!
//! Layout of the binary buffer, in order, each view 4-byte aligned: the
//! meshes (positions, then indices), the keyframe times, then the outputs
//! of each channel. Numbers are float32, as glTF requires.

use base64::Engine as _;
use serde_json::{Value, json};

use crate::error::ExportError;
use crate::record::Animation;

/// What to put in the glTF besides the bones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GltfOptions {
    /// Also one node (and a small cube) per particle, animated by translation. Default off.
    pub particles: bool,
}

/// Half the thickness of a bone's box, m.
const BONE_HALF_WIDTH: f32 = 0.01;
/// Half the size of a particle's cube, m.
const PARTICLE_HALF_SIZE: f32 = 0.012;

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The binary buffer and the JSON arrays that describe it, built together.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn align(&mut self) {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
    }

    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        self.align();
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A float accessor of `kind` (`SCALAR`, `VEC3`, `VEC4`) over `values` (`width` per element).
    fn floats(
        &mut self,
        values: &[f32],
        width: usize,
        kind: &str,
        target: Option<u32>,
        bounds: bool,
    ) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let mut a = json!({
            "bufferView": view, "componentType": FLOAT, "count": values.len() / width, "type": kind,
        });
        if bounds {
            let mut min = vec![f32::INFINITY; width];
            let mut max = vec![f32::NEG_INFINITY; width];
            for chunk in values.chunks_exact(width) {
                for (i, v) in chunk.iter().enumerate() {
                    min[i] = min[i].min(*v);
                    max[i] = max[i].max(*v);
                }
            }
            a["min"] = json!(min);
            a["max"] = json!(max);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn indices(&mut self, values: &[u16]) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view, "componentType": UNSIGNED_SHORT, "count": values.len(), "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }

    /// A box mesh centred on the origin: its POSITION and indices accessors.
    fn cuboid(&mut self, hx: f32, hy: f32, hz: f32) -> (usize, usize) {
        let mut positions = Vec::with_capacity(24);
        for &x in &[-hx, hx] {
            for &y in &[-hy, hy] {
                for &z in &[-hz, hz] {
                    positions.extend_from_slice(&[x, y, z]);
                }
            }
        }
        // Corners are numbered x·4 + y·2 + z; two counter-clockwise triangles per face, seen from outside.
        const FACES: [u16; 36] = [
            0, 1, 3, 0, 3, 2, // -x
            4, 6, 7, 4, 7, 5, // +x
            0, 4, 5, 0, 5, 1, // -y
            2, 3, 7, 2, 7, 6, // +y
            0, 2, 6, 0, 6, 4, // -z
            1, 5, 7, 1, 7, 3, // +z
        ];
        let p = self.floats(&positions, 3, "VEC3", Some(ARRAY_BUFFER), true);
        let i = self.indices(&FACES);
        (p, i)
    }
}

fn narrow(v: f64) -> f32 {
    // glTF stores float32; the nearest float32 is within 6e-8 relative.
    v as f32
}

fn document(a: &Animation, options: GltfOptions) -> Result<(Value, Vec<u8>), ExportError> {
    if a.times.len() < 2 {
        return Err(ExportError::Encode(
            "an animation needs at least two keyframes; give more --seconds".to_owned(),
        ));
    }
    let mut b = Builder::default();
    let mut meshes = Vec::new();
    let mut nodes = vec![json!({"name": a.creature, "children": []})];
    let mut bone_nodes = Vec::new();
    for bone in &a.bones {
        let (pos, idx) = b.cuboid(narrow(bone.length * 0.5), BONE_HALF_WIDTH, BONE_HALF_WIDTH);
        meshes.push(json!({"name": bone.name, "primitives": [{"attributes": {"POSITION": pos}, "indices": idx, "material": 0}]}));
        nodes.push(json!({"name": bone.name, "mesh": meshes.len() - 1}));
        bone_nodes.push(nodes.len() - 1);
    }
    let mut particle_nodes = Vec::new();
    if options.particles {
        let (pos, idx) = b.cuboid(PARTICLE_HALF_SIZE, PARTICLE_HALF_SIZE, PARTICLE_HALF_SIZE);
        meshes.push(json!({"name": "particle", "primitives": [{"attributes": {"POSITION": pos}, "indices": idx, "material": 1}]}));
        let mesh = meshes.len() - 1;
        for p in &a.particles {
            nodes.push(json!({"name": p.name, "mesh": mesh}));
            particle_nodes.push(nodes.len() - 1);
        }
    }
    let children: Vec<usize> = bone_nodes.iter().chain(&particle_nodes).copied().collect();
    nodes[0]["children"] = json!(children);

    let times: Vec<f32> = a.times.iter().map(|&t| narrow(t)).collect();
    let input = b.floats(&times, 1, "SCALAR", None, true);
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut channel = |b: &mut Builder, node: usize, path: &str, values: Vec<f32>, width: usize| {
        let kind = if width == 3 { "VEC3" } else { "VEC4" };
        let output = b.floats(&values, width, kind, None, false);
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels
            .push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}));
    };
    for (bone, &node) in a.bones.iter().zip(&bone_nodes) {
        let t: Vec<f32> = (0..a.times.len())
            .flat_map(|k| [narrow(bone.x[k]), narrow(bone.y[k]), 0.0])
            .collect();
        let r: Vec<f32> = bone
            .angle
            .iter()
            .flat_map(|&angle| {
                let (s, c) = (libm::sin(angle * 0.5), libm::cos(angle * 0.5));
                [0.0, 0.0, narrow(s), narrow(c)]
            })
            .collect();
        channel(&mut b, node, "translation", t, 3);
        channel(&mut b, node, "rotation", r, 4);
    }
    for (p, &node) in a.particles.iter().zip(&particle_nodes) {
        let t: Vec<f32> = (0..a.times.len())
            .flat_map(|k| [narrow(p.x[k]), narrow(p.y[k]), 0.0])
            .collect();
        channel(&mut b, node, "translation", t, 3);
    }
    if a.root_motion_track {
        let x0 = a.root_x[0];
        let t: Vec<f32> = a
            .root_x
            .iter()
            .flat_map(|&x| [narrow(x - x0), 0.0, 0.0])
            .collect();
        channel(&mut b, 0, "translation", t, 3);
    }
    b.align();
    let name = if a.cycle.is_some() { "cycle" } else { "motion" };
    let mut materials = vec![
        json!({"name": "bone", "pbrMetallicRoughness": {"baseColorFactor": [0.85, 0.55, 0.25, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}}),
    ];
    if options.particles {
        materials.push(json!({"name": "particle", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.3, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}}));
    }
    let doc = json!({
        "asset": {"version": "2.0", "generator": concat!("sinew ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": a.creature, "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "animations": [{"name": name, "samplers": samplers, "channels": channels}],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": b.bin.len()}],
        "extras": {
            "format": "sinew glTF export",
            "fps": a.fps,
            "physics_hz": a.physics_hz,
            "in_place": a.in_place,
            "loop_error_m": a.cycle.as_ref().map(|c| c.loop_error),
            "root_motion_per_cycle_m": a.cycle.as_ref().map(|c| c.root_motion),
        },
    });
    Ok((doc, b.bin))
}

/// The animation as a binary glTF (`.glb`): one file with the JSON and the buffer.
///
/// # Errors
/// [`ExportError::Encode`] for an animation with fewer than two keyframes.
pub fn to_glb(a: &Animation, options: GltfOptions) -> Result<Vec<u8>, ExportError> {
    let (doc, bin) = document(a, options)?;
    let mut json = serde_json::to_vec(&doc).map_err(|e| ExportError::Encode(e.to_string()))?;
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let as_u32 = |n: usize| {
        u32::try_from(n).map_err(|_| {
            ExportError::Encode(
                "the animation is larger than 4 GiB; export fewer --seconds or --fps".to_owned(),
            )
        })
    };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&as_u32(total)?.to_le_bytes());
    out.extend_from_slice(&as_u32(json.len())?.to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&as_u32(bin.len())?.to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}

/// The animation as a text glTF (`.gltf`) with the buffer embedded as a base64 data URI.
///
/// # Errors
/// [`ExportError::Encode`] for an animation with fewer than two keyframes.
pub fn to_gltf(a: &Animation, options: GltfOptions) -> Result<String, ExportError> {
    let (mut doc, bin) = document(a, options)?;
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    doc["buffers"][0]["uri"] = json!(uri);
    serde_json::to_string_pretty(&doc)
        .map(|s| s + "\n")
        .map_err(|e| ExportError::Encode(e.to_string()))
}
