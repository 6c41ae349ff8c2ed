//! BVH (Biovision Hierarchy) motion files: a streaming parser and a writer that round-trips.
//!
//! A BVH file has two parts. `HIERARCHY` nests `ROOT`/`JOINT` blocks, each with an `OFFSET`
//! (the joint's position in its parent's frame, in file units) and a `CHANNELS` list (the
//! motion values stored for it, in order: any of `X/Y/Zposition`, `X/Y/Zrotation`, degrees),
//! and `End Site` blocks (an offset only, the tip of a leaf bone). `MOTION` gives `Frames: N`,
//! `Frame Time: dt` (seconds) and then one line per frame with every joint's channel values,
//! in hierarchy order.
//!
//! The parser accepts the flavours met in practice: any Euler order on any joint, position
//! channels on any joint (even listed after the rotations), no End Site, CRLF/LF/mixed line
//! endings, tabs or spaces, scientific notation, names with colons or dots. A header frame
//! count that disagrees with the data gives a [`Warning`], not an error. Every error carries
//! the line and column ([`BvhError`]); nothing panics on bad input.
//!
//! [`BvhStream`] takes the text in chunks of any size (the browser feeds a 100 MB file piece
//! by piece from a worker and shows progress); [`parse`] is the one-shot form.
//!
//! Files: this one holds the types, the writer and [`parse`]; `stream.rs` the line-by-line
//! parser ([`BvhStream`]: header tokens, MOTION header, frame lines); `hierarchy.rs` the
//! HIERARCHY section (joints, offsets, channels, end sites).

mod hierarchy;
mod stream;

pub use stream::BvhStream;

use std::fmt;

/// One channel of a joint: a translation (file units) or a rotation (degrees) about an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

impl Channel {
    /// Parses a channel name, case-insensitively (`Xrotation`, `xROTATION`, ...).
    pub fn from_name(s: &str) -> Option<Channel> {
        Some(match s.to_ascii_lowercase().as_str() {
            "xposition" => Channel::Xposition,
            "yposition" => Channel::Yposition,
            "zposition" => Channel::Zposition,
            "xrotation" => Channel::Xrotation,
            "yrotation" => Channel::Yrotation,
            "zrotation" => Channel::Zrotation,
            _ => return None,
        })
    }

    /// The canonical BVH name.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// Axis index: 0 = x, 1 = y, 2 = z.
    pub fn axis(self) -> usize {
        match self {
            Channel::Xposition | Channel::Xrotation => 0,
            Channel::Yposition | Channel::Yrotation => 1,
            Channel::Zposition | Channel::Zrotation => 2,
        }
    }

    /// True for a rotation channel (degrees), false for a position channel (file units).
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }
}

/// A joint of the hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name as written after `ROOT`/`JOINT` (may hold colons, dots, spaces).
    pub name: String,
    /// Index of the parent joint; `None` for a root.
    pub parent: Option<usize>,
    /// Rest position in the parent's frame (file units).
    pub offset: [f64; 3],
    /// The channels stored for this joint, in file order.
    pub channels: Vec<Channel>,
    /// Index of this joint's first channel in a frame's values.
    pub channel_start: usize,
}

/// An `End Site`: the tip of a leaf bone, fixed in its parent joint's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct EndSite {
    /// The joint that holds it.
    pub parent: usize,
    /// Position in the parent's frame (file units).
    pub offset: [f64; 3],
}

/// Something odd that the parser accepted.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// 1-based line it refers to.
    pub line: usize,
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

/// A parse failure at a place in the text (1-based line and column, in characters).
#[derive(Clone, Debug, PartialEq)]
pub struct BvhError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl fmt::Display for BvhError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for BvhError {}

/// A header token (a word, `{` or `}`) and where it starts (1-based line and column).
#[derive(Clone, Debug)]
struct Tok {
    text: String,
    line: usize,
    column: usize,
}

fn err<T>(line: usize, column: usize, message: impl Into<String>) -> Result<T, BvhError> {
    Err(BvhError {
        line,
        column,
        message: message.into(),
    })
}

/// A parsed BVH file.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// Joints in file order (a parent always comes before its children).
    pub joints: Vec<Joint>,
    /// End sites in file order.
    pub end_sites: Vec<EndSite>,
    /// Seconds between frames (`Frame Time`).
    pub frame_time: f64,
    /// Number of frames kept.
    pub frames: usize,
    /// Channel values, `frames × channels`, frame-major (file units and degrees).
    pub motion: Vec<f64>,
    /// What the parser accepted but found odd (frame count mismatch, truncated last line...).
    pub warnings: Vec<Warning>,
}

impl Bvh {
    /// Channels per frame.
    pub fn channels(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// The values of frame `f` (panics if `f >= frames`; use [`Bvh::frames`]).
    pub fn frame(&self, f: usize) -> &[f64] {
        let c = self.channels();
        &self.motion[f * c..(f + 1) * c]
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// A copy holding frames `start..end` only.
    pub fn slice(&self, start: usize, end: usize) -> Result<Bvh, String> {
        if start >= end || end > self.frames {
            return Err(format!(
                "frame range {start}..{end} is empty or outside 0..{}",
                self.frames
            ));
        }
        let c = self.channels();
        Ok(Bvh {
            motion: self.motion[start * c..end * c].to_vec(),
            frames: end - start,
            warnings: Vec::new(),
            ..self.clone()
        })
    }

    /// The file as BVH text (tabs, LF). Numbers use the shortest form that reads back as the
    /// same `f64`, so `parse(write(b))` gives back `b` exactly.
    pub fn to_text(&self) -> String {
        let mut out = String::with_capacity(64 * self.joints.len() + 12 * self.motion.len());
        out.push_str("HIERARCHY\n");
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.joints.len()];
        let mut ends: Vec<Vec<usize>> = vec![Vec::new(); self.joints.len()];
        for (j, joint) in self.joints.iter().enumerate() {
            if let Some(p) = joint.parent {
                children[p].push(j);
            }
        }
        for (e, site) in self.end_sites.iter().enumerate() {
            ends[site.parent].push(e);
        }
        // iterative depth-first walk: (joint, depth, opened?)
        let mut stack: Vec<(usize, usize, bool)> = self
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.parent.is_none())
            .map(|(i, _)| (i, 0, false))
            .rev()
            .collect();
        while let Some((j, depth, opened)) = stack.pop() {
            let tab = "\t".repeat(depth);
            if opened {
                for &e in &ends[j] {
                    let o = self.end_sites[e].offset;
                    out.push_str(&format!(
                        "{tab}\tEnd Site\n{tab}\t{{\n{tab}\t\tOFFSET {} {} {}\n{tab}\t}}\n",
                        o[0], o[1], o[2]
                    ));
                }
                out.push_str(&format!("{tab}}}\n"));
                continue;
            }
            let joint = &self.joints[j];
            let kw = if joint.parent.is_none() {
                "ROOT"
            } else {
                "JOINT"
            };
            let o = joint.offset;
            out.push_str(&format!(
                "{tab}{kw} {}\n{tab}{{\n{tab}\tOFFSET {} {} {}\n",
                joint.name, o[0], o[1], o[2]
            ));
            if !joint.channels.is_empty() {
                let names: Vec<&str> = joint.channels.iter().map(|c| c.name()).collect();
                out.push_str(&format!(
                    "{tab}\tCHANNELS {} {}\n",
                    names.len(),
                    names.join(" ")
                ));
            }
            stack.push((j, depth, true));
            for &c in children[j].iter().rev() {
                stack.push((c, depth + 1, false));
            }
        }
        out.push_str(&format!(
            "MOTION\nFrames: {}\nFrame Time: {}\n",
            self.frames, self.frame_time
        ));
        let c = self.channels();
        for f in 0..self.frames {
            let vals = &self.motion[f * c..(f + 1) * c];
            for (i, v) in vals.iter().enumerate() {
                if i > 0 {
                    out.push(' ');
                }
                out.push_str(&v.to_string());
            }
            out.push('\n');
        }
        out
    }
}

/// Parses a whole BVH text.
pub fn parse(text: &str) -> Result<Bvh, BvhError> {
    let mut s = BvhStream::new();
    s.push(text)?;
    s.finish()
}

/// Parses the hierarchy and MOTION header of a text that may stop before (or hold no) frame
/// lines: the result has the frames it holds, possibly none. Used to rebuild a file from its
/// header and motion values sent separately (e.g. from a worker).
pub fn parse_hierarchy(text: &str) -> Result<Bvh, BvhError> {
    let mut s = BvhStream::new();
    s.allow_empty = true;
    s.push(text)?;
    s.finish()
}

impl Bvh {
    /// Replaces the motion with `motion` (`frames × channels` values, frame-major, finite).
    pub fn set_motion(&mut self, motion: Vec<f64>) -> Result<(), String> {
        self.check_whole_frames(motion.len())?;
        self.check_finite(&motion, 0)?;
        self.frames = motion.len() / self.channels();
        self.motion = motion;
        Ok(())
    }

    /// Fails unless `values` motion values make whole frames of this hierarchy's channels.
    pub fn check_whole_frames(&self, values: usize) -> Result<(), String> {
        let c = self.channels();
        if c == 0 || !values.is_multiple_of(c) {
            return Err(format!(
                "{values} motion values do not make whole frames of {c} channels"
            ));
        }
        Ok(())
    }

    /// Fails at the first value of `values` that is not finite, naming its frame and joint;
    /// `values` starts at index `offset` of the motion (frame-major), so a caller can check the
    /// motion a chunk at a time.
    pub fn check_finite(&self, values: &[f64], offset: usize) -> Result<(), String> {
        let Some(k) = values.iter().position(|v| !v.is_finite()) else {
            return Ok(());
        };
        let i = offset + k;
        let c = self.channels().max(1);
        let j = self
            .joints
            .iter()
            .rfind(|j| j.channel_start <= i % c)
            .map_or("?", |j| j.name.as_str());
        Err(format!("non-finite value at frame {}, joint '{j}'", i / c))
    }
}
