//! JS wrappers of [`crate::common::bvh`] and [`crate::common::skeleton`]: a streaming BVH parser (for a Web
//! Worker) and a clip with FK sampling, unit/axis detection and BVH export. World output is in
//! metres, Y-up (the detected unit and up axis applied).

use wasm_bindgen::prelude::*;

use super::*;
use crate::common::bvh::{self, Bvh, BvhStream};
use crate::common::skeleton::units::Units;
use crate::common::skeleton::{Clip, Pose};

/// [`BvhStream`] for JS: `push` text chunks, then `finish`.
#[wasm_bindgen]
pub struct BvhStreamJs {
    s: Option<BvhStream>,
}

impl Default for BvhStreamJs {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen]
impl BvhStreamJs {
    #[wasm_bindgen(constructor)]
    pub fn new() -> BvhStreamJs {
        BvhStreamJs {
            s: Some(BvhStream::new()),
        }
    }

    /// Feeds a chunk. Throws "line L, column C: ..." on bad input.
    pub fn push(&mut self, chunk: &str) -> Result<(), JsError> {
        let s = self
            .s
            .as_mut()
            .ok_or_else(|| js_err("stream already finished".into()))?;
        s.push(chunk).map_err(|e| js_err(e.to_string()))
    }

    /// Lines read so far.
    pub fn lines(&self) -> f64 {
        self.s.as_ref().map_or(0.0, |s| s.lines() as f64)
    }

    /// Ends the input and returns the clip. Throws on bad input.
    pub fn finish(&mut self) -> Result<MocapClipJs, JsError> {
        let s = self
            .s
            .take()
            .ok_or_else(|| js_err("stream already finished".into()))?;
        let b = s.finish().map_err(|e| js_err(e.to_string()))?;
        Ok(MocapClipJs::build(b))
    }

    /// Ends the stream without building the clip (a worker's job: the page builds it with
    /// [`MocapClipBuilderJs`]). Throws like `finish`.
    pub fn finish_parts(&mut self) -> Result<BvhPartsJs, JsError> {
        let s = self
            .s
            .take()
            .ok_or_else(|| js_err("stream already finished".into()))?;
        let bvh = s.finish().map_err(|e| js_err(e.to_string()))?;
        Ok(BvhPartsJs { bvh })
    }
}

/// A parsed file taken apart for a hand-over between threads: hierarchy text, values, warnings.
#[wasm_bindgen]
pub struct BvhPartsJs {
    bvh: Bvh,
}

#[wasm_bindgen]
impl BvhPartsJs {
    /// The hierarchy and MOTION header, without frames.
    pub fn header_text(&self) -> String {
        header_text(&self.bvh)
    }

    /// All channel values, frame-major; moves them out (a second call gives none).
    pub fn take_motion(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.bvh.motion)
    }

    /// Parser warnings, "line L: ..." each.
    pub fn warnings(&self) -> Vec<String> {
        warning_texts(&self.bvh)
    }
}

/// Builds a clip from the parts of [`BvhPartsJs`] a slice at a time, so that a page can take in
/// a huge clip between animation frames: `new`, `push_values` (chunks of the motion), `seal`,
/// `step` until it returns true, `finish`.
#[wasm_bindgen]
pub struct MocapClipBuilderJs {
    bvh: Bvh,
    values: Vec<f64>,
    clip: Clip,
    sealed: bool,
}

#[wasm_bindgen]
impl MocapClipBuilderJs {
    /// Throws on a header that does not parse. `values` is how many motion values will come.
    #[wasm_bindgen(constructor)]
    pub fn new(
        header: &str,
        values: f64,
        warnings: Vec<String>,
    ) -> Result<MocapClipBuilderJs, JsError> {
        let mut bvh = bvh::parse_hierarchy(header).map_err(|e| js_err(e.to_string()))?;
        bvh.warnings = warnings
            .into_iter()
            .map(|m| bvh::Warning {
                line: 0,
                message: m,
            })
            .collect();
        let clip = Clip::empty_for(&bvh);
        Ok(MocapClipBuilderJs {
            bvh,
            values: Vec::with_capacity(values.max(0.0) as usize),
            clip,
            sealed: false,
        })
    }

    /// Appends motion values (frame-major, as `BvhPartsJs::take_motion` gave them). Throws at a
    /// value that is not finite (with its frame and joint): the values are checked here, a
    /// chunk at a time, so that `seal` has nothing left to scan.
    pub fn push_values(&mut self, chunk: &[f64]) -> Result<(), JsError> {
        self.bvh
            .check_finite(chunk, self.values.len())
            .map_err(js_err)?;
        self.values.extend_from_slice(chunk);
        Ok(())
    }

    /// Ends the values. Throws when they do not make whole frames.
    pub fn seal(&mut self) -> Result<(), JsError> {
        if !self.sealed {
            let n = self.values.len();
            self.bvh.check_whole_frames(n).map_err(js_err)?;
            // finite: push_values checked every value
            self.bvh.frames = n / self.bvh.channels();
            self.bvh.motion = std::mem::take(&mut self.values);
            self.clip = Clip::empty_for(&self.bvh);
            self.sealed = true;
        }
        Ok(())
    }

    /// Frames in the file (0 until sealed).
    pub fn frames(&self) -> f64 {
        self.bvh.frames as f64
    }

    /// Frames built so far.
    pub fn built(&self) -> f64 {
        self.clip.frames() as f64
    }

    /// Builds up to `count` more frames; true when all are built. Seals first.
    pub fn step(&mut self, count: u32) -> Result<bool, JsError> {
        self.seal()?;
        self.clip.push_bvh_frames(&self.bvh, count as usize);
        Ok(self.clip.frames() >= self.bvh.frames || self.clip.skeleton.is_empty())
    }

    /// The clip (seals and builds what is left first).
    pub fn finish(mut self) -> Result<MocapClipJs, JsError> {
        self.seal()?;
        self.clip.push_bvh_frames(&self.bvh, usize::MAX);
        let units = Units::detect(&self.clip);
        Ok(MocapClipJs {
            bvh: self.bvh,
            clip: self.clip,
            units,
        })
    }
}

/// The hierarchy and MOTION header of `b`, without frames (and without copying them).
fn header_text(b: &Bvh) -> String {
    Bvh {
        joints: b.joints.clone(),
        end_sites: b.end_sites.clone(),
        frame_time: b.frame_time,
        frames: 0,
        motion: Vec::new(),
        warnings: Vec::new(),
    }
    .to_text()
}

/// A parsed BVH clip.
#[wasm_bindgen]
pub struct MocapClipJs {
    bvh: Bvh,
    clip: Clip,
    units: Units,
}

impl MocapClipJs {
    fn build(bvh: Bvh) -> MocapClipJs {
        let clip = Clip::from_bvh(&bvh);
        let units = Units::detect(&clip);
        MocapClipJs { bvh, clip, units }
    }

    fn world(&self, pose: &Pose) -> Vec<f32> {
        let w = self.clip.skeleton.fk(pose);
        let mut out =
            Vec::with_capacity(3 * (w.position.len() + w.end_site.len()) + 4 * w.rotation.len());
        for p in w.position.iter().chain(&w.end_site) {
            let q = self.units.point(*p);
            out.extend_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
        }
        let r0 = self.units.rotation();
        for r in &w.rotation {
            let q = r0 * *r;
            out.extend_from_slice(&[q.x as f32, q.y as f32, q.z as f32, q.w as f32]);
        }
        out
    }
}

#[wasm_bindgen]
impl MocapClipJs {
    /// Parses a whole BVH text. Throws "line L, column C: ..." on bad input.
    pub fn parse(text: &str) -> Result<MocapClipJs, JsError> {
        bvh::parse(text)
            .map(MocapClipJs::build)
            .map_err(|e| js_err(e.to_string()))
    }

    /// Rebuilds a clip from `header_text()` and `motion()` of another (a worker's) clip.
    pub fn from_parts(
        header: &str,
        motion: Vec<f64>,
        warnings: Vec<String>,
    ) -> Result<MocapClipJs, JsError> {
        let mut b = MocapClipBuilderJs::new(header, 0.0, warnings)?;
        b.values = motion;
        b.finish()
    }

    /// The hierarchy and MOTION header, without frames.
    pub fn header_text(&self) -> String {
        header_text(&self.bvh)
    }

    /// All channel values, frame-major (file units, degrees).
    pub fn motion(&self) -> Vec<f64> {
        self.bvh.motion.clone()
    }

    /// Parser warnings, "line L: ..." each.
    pub fn warnings(&self) -> Vec<String> {
        warning_texts(&self.bvh)
    }

    pub fn joint_count(&self) -> u32 {
        self.bvh.joints.len() as u32
    }

    pub fn end_site_count(&self) -> u32 {
        self.bvh.end_sites.len() as u32
    }

    /// Joint names, in order.
    pub fn names(&self) -> Vec<String> {
        self.bvh.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Parent index per joint, −1 for a root.
    pub fn parents(&self) -> Vec<i32> {
        self.bvh
            .joints
            .iter()
            .map(|j| j.parent.map_or(-1, |p| p as i32))
            .collect()
    }

    /// Parent joint per end site.
    pub fn end_site_parents(&self) -> Vec<u32> {
        self.bvh.end_sites.iter().map(|e| e.parent as u32).collect()
    }

    /// Channel names of joint `j`, space-separated ("" for a bad index).
    pub fn channels(&self, j: u32) -> String {
        self.bvh.joints.get(j as usize).map_or(String::new(), |j| {
            j.channels
                .iter()
                .map(|c| c.name())
                .collect::<Vec<_>>()
                .join(" ")
        })
    }

    pub fn frames(&self) -> u32 {
        self.bvh.frames as u32
    }

    /// Seconds per frame.
    pub fn frame_time(&self) -> f64 {
        self.bvh.frame_time
    }

    /// (frames − 1) · frame_time (s).
    pub fn duration(&self) -> f64 {
        self.clip.duration()
    }

    /// Detected unit: "m", "cm", "mm", "inch" or "cmu".
    pub fn unit(&self) -> String {
        self.units.unit.to_string()
    }

    /// Detected up axis: "Y" or "Z".
    pub fn up(&self) -> String {
        self.units.up.name().to_string()
    }

    /// Metres per file unit.
    pub fn scale(&self) -> f64 {
        self.units.scale
    }

    /// Median body height (file units).
    pub fn height(&self) -> f64 {
        self.units.height
    }

    /// Overrides the detection: `unit` one of "m", "cm", "mm", "inch", "cmu"; `up` "Y" or "Z".
    pub fn set_units(&mut self, unit: &str, up: &str) -> Result<(), JsError> {
        let (name, scale) = crate::common::skeleton::units::UNITS
            .iter()
            .find(|(n, _)| *n == unit)
            .ok_or_else(|| js_err(format!("unknown unit '{unit}'")))?;
        self.units.unit = name;
        self.units.scale = *scale;
        self.units.up = match up {
            "Y" => crate::common::skeleton::units::UpAxis::Y,
            "Z" => crate::common::skeleton::units::UpAxis::Z,
            _ => return Err(js_err(format!("up must be Y or Z, got '{up}'"))),
        };
        Ok(())
    }

    /// World pose of frame `f` (clamped): joint positions (3·J), end-site positions (3·E),
    /// then joint rotations as quaternions x y z w (4·J); metres, Y-up.
    pub fn frame_world(&self, f: u32) -> Vec<f32> {
        self.world(&self.clip.pose(f as usize))
    }

    /// World pose at time `t` (s), slerp between frames, same layout as `frame_world`. With
    /// `looped`, time wraps and the root advances by its displacement each cycle.
    pub fn sample_world(&self, t: f64, looped: bool) -> Vec<f32> {
        let pose = if looped {
            self.clip.sample_looped(t, self.units.up.index())
        } else {
            self.clip.sample(t)
        };
        self.world(&pose)
    }

    /// Frames `start..end` as BVH text. Throws on an empty or out-of-range selection.
    pub fn export(&self, start: u32, end: u32) -> Result<String, JsError> {
        self.bvh
            .slice(start as usize, end as usize)
            .map(|b| b.to_text())
            .map_err(js_err)
    }
}

/// Parses `text` and returns its frame count (for the parse-throughput benchmark: the same
/// work as `pantin mocap bench`, no FK). Throws on bad input.
#[wasm_bindgen]
pub fn bvh_parse_frames(text: &str) -> Result<u32, JsError> {
    bvh::parse(text)
        .map(|b| b.frames as u32)
        .map_err(|e| js_err(e.to_string()))
}

fn warning_texts(b: &Bvh) -> Vec<String> {
    b.warnings
        .iter()
        .map(|w| {
            if w.line > 0 {
                w.to_string()
            } else {
                w.message.clone()
            }
        })
        .collect()
}
