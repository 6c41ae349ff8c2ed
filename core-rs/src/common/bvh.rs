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

/// Most frames × channels reserved up front from the header's count (a bogus `Frames:` must
/// not allocate gigabytes before any data is read).
const MAX_RESERVE: usize = 1 << 22;
/// Most channels one joint may have (3 positions + 3 rotations).
const MAX_CHANNELS: usize = 6;

#[derive(Clone, Debug)]
struct Tok {
    text: String,
    line: usize,
    column: usize,
}

enum Phase {
    /// Collecting header tokens until `MOTION`.
    Header,
    /// After `MOTION`: waiting for `Frames:` and `Frame Time:`.
    Meta,
    /// Frame lines.
    Data,
}

/// Incremental BVH parser: [`push`](BvhStream::push) text in chunks of any size (split
/// anywhere, even inside a line), then [`finish`](BvhStream::finish).
pub struct BvhStream {
    phase: Phase,
    /// 1-based number of the last line handled.
    line: usize,
    /// Unfinished last line of the previous chunk.
    carry: String,
    toks: Vec<Tok>,
    /// Joint names seen (duplicates get a warning).
    names: std::collections::HashSet<String>,
    joints: Vec<Joint>,
    end_sites: Vec<EndSite>,
    channels: usize,
    /// Joint of each channel (for messages).
    channel_joint: Vec<usize>,
    header_frames: Option<usize>,
    frame_time: Option<f64>,
    motion: Vec<f64>,
    frames: usize,
    /// A data line with too few values: an error if more data follows, a dropped last
    /// frame if it ends the file. (line, values found)
    short_line: Option<(usize, usize)>,
    /// First extra data line after the header's frame count, and how many there were.
    extra: Option<(usize, usize)>,
    warnings: Vec<Warning>,
    /// Accept a file without frame lines ([`parse_hierarchy`]).
    allow_empty: bool,
}

impl Default for BvhStream {
    fn default() -> Self {
        Self::new()
    }
}

fn err<T>(line: usize, column: usize, message: impl Into<String>) -> Result<T, BvhError> {
    Err(BvhError {
        line,
        column,
        message: message.into(),
    })
}

/// 1-based character column of `part`, a sub-slice of `line`.
fn column_of(line: &str, part: &str) -> usize {
    let at = (part.as_ptr() as usize).saturating_sub(line.as_ptr() as usize);
    line.get(..at).map_or(at, |p| p.chars().count()) + 1
}

impl BvhStream {
    pub fn new() -> BvhStream {
        BvhStream {
            phase: Phase::Header,
            line: 0,
            carry: String::new(),
            toks: Vec::new(),
            names: Default::default(),
            joints: Vec::new(),
            end_sites: Vec::new(),
            channels: 0,
            channel_joint: Vec::new(),
            header_frames: None,
            frame_time: None,
            motion: Vec::new(),
            frames: 0,
            short_line: None,
            extra: None,
            warnings: Vec::new(),
            allow_empty: false,
        }
    }

    /// Lines handled so far.
    pub fn lines(&self) -> usize {
        self.line
    }

    /// Complete frames read so far.
    pub fn frames_read(&self) -> usize {
        self.frames
    }

    /// Feeds the next piece of text.
    pub fn push(&mut self, chunk: &str) -> Result<(), BvhError> {
        let mut rest = chunk;
        if !self.carry.is_empty() {
            match rest.find('\n') {
                None => {
                    self.carry.push_str(rest);
                    return Ok(());
                }
                Some(i) => {
                    let mut l = std::mem::take(&mut self.carry);
                    l.push_str(&rest[..i]);
                    self.handle_line(&l)?;
                    rest = &rest[i + 1..];
                }
            }
        }
        while let Some(i) = rest.find('\n') {
            self.handle_line(&rest[..i])?;
            rest = &rest[i + 1..];
        }
        self.carry.push_str(rest);
        Ok(())
    }

    /// Ends the input and returns the file.
    pub fn finish(mut self) -> Result<Bvh, BvhError> {
        if !self.carry.is_empty() {
            let l = std::mem::take(&mut self.carry);
            self.handle_line(&l)?;
        }
        match self.phase {
            Phase::Header => {
                if self.joints.is_empty() && self.toks.is_empty() {
                    return err(self.line.max(1), 1, "empty file: no HIERARCHY");
                }
                return err(
                    self.line.max(1),
                    1,
                    "the file ends before its MOTION section",
                );
            }
            Phase::Meta => {
                let what = if self.header_frames.is_none() {
                    "Frames:"
                } else {
                    "Frame Time:"
                };
                return err(
                    self.line.max(1),
                    1,
                    format!("the file ends before the '{what}' line of MOTION"),
                );
            }
            Phase::Data => {}
        }
        let n = self.header_frames.unwrap_or(0);
        if let Some((line, found)) = self.short_line {
            self.warnings.push(Warning {
                line,
                message: format!(
                    "last data line is truncated ({found} of {} values): dropped",
                    self.channels
                ),
            });
        }
        if let Some((line, count)) = self.extra {
            self.warnings.push(Warning {
                line,
                message: format!(
                    "{count} data line(s) after the {n} frames the header announces: ignored"
                ),
            });
        }
        if self.frames < n && !self.allow_empty {
            self.warnings.push(Warning {
                line: self.line,
                message: format!(
                    "the header announces {n} frames but the file has {}: using {}",
                    self.frames, self.frames
                ),
            });
        }
        if self.frames == 0 && self.channels > 0 && !self.allow_empty {
            return err(self.line.max(1), 1, "no frame data after 'Frame Time:'");
        }
        Ok(Bvh {
            joints: self.joints,
            end_sites: self.end_sites,
            frame_time: self.frame_time.unwrap_or(0.0),
            frames: self.frames,
            motion: self.motion,
            warnings: self.warnings,
        })
    }

    fn handle_line(&mut self, raw: &str) -> Result<(), BvhError> {
        self.line += 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        match self.phase {
            Phase::Header => self.header_line(line),
            Phase::Meta => self.meta_line(line),
            Phase::Data => self.data_line(line),
        }
    }

    fn header_line(&mut self, line: &str) -> Result<(), BvhError> {
        let line = if self.line == 1 {
            line.trim_start_matches('\u{feff}')
        } else {
            line
        };
        let first_new = self.toks.len();
        let mut col = 0usize;
        let mut cur = String::new();
        let mut cur_col = 0usize;
        let flush = |cur: &mut String, cur_col: usize, toks: &mut Vec<Tok>, line: usize| {
            if !cur.is_empty() {
                toks.push(Tok {
                    text: std::mem::take(cur),
                    line,
                    column: cur_col,
                });
            }
        };
        for ch in line.chars() {
            col += 1;
            if ch.is_whitespace() {
                flush(&mut cur, cur_col, &mut self.toks, self.line);
            } else if ch == '{' || ch == '}' {
                flush(&mut cur, cur_col, &mut self.toks, self.line);
                self.toks.push(Tok {
                    text: ch.to_string(),
                    line: self.line,
                    column: col,
                });
            } else {
                if cur.is_empty() {
                    cur_col = col;
                }
                cur.push(ch);
            }
        }
        flush(&mut cur, cur_col, &mut self.toks, self.line);
        if let Some(m) = self.toks[first_new..]
            .iter()
            .position(|t| t.text.eq_ignore_ascii_case("MOTION"))
            .map(|i| first_new + i)
        {
            let motion = self.toks[m].clone();
            if m + 1 < self.toks.len() {
                let t = &self.toks[m + 1];
                return err(
                    t.line,
                    t.column,
                    format!("unexpected '{}' after MOTION", t.text),
                );
            }
            self.toks.truncate(m);
            self.hierarchy(&motion)?;
            self.toks = Vec::new();
            self.phase = Phase::Meta;
        }
        Ok(())
    }

    /// Builds the joints from the header tokens (iteratively: deep nesting cannot overflow).
    fn hierarchy(&mut self, motion: &Tok) -> Result<(), BvhError> {
        let toks = std::mem::take(&mut self.toks);
        let Some(first) = toks.first() else {
            return err(motion.line, motion.column, "MOTION before any HIERARCHY");
        };
        if first.text != "HIERARCHY" {
            return err(
                first.line,
                first.column,
                format!("expected 'HIERARCHY', found '{}'", first.text),
            );
        }
        /// An open block: a joint (index) or an end site (index), with whether OFFSET was seen.
        enum Block {
            Joint(usize, bool, bool),
            End(usize, bool),
        }
        let mut stack: Vec<Block> = Vec::new();
        let mut i = 1;
        let number = |i: usize| -> Result<f64, BvhError> {
            let Some(t) = toks.get(i) else {
                return err(motion.line, motion.column, "OFFSET needs 3 numbers");
            };
            match t.text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => err(
                    t.line,
                    t.column,
                    format!("non-finite OFFSET value '{}'", t.text),
                ),
                Err(_) => err(
                    t.line,
                    t.column,
                    format!("expected a number in OFFSET, found '{}'", t.text),
                ),
            }
        };
        while i < toks.len() {
            let t = &toks[i];
            let top_joint = match stack.last() {
                Some(Block::Joint(j, _, _)) => Some(*j),
                _ => None,
            };
            match t.text.as_str() {
                "ROOT" | "JOINT" => {
                    let is_root = t.text == "ROOT";
                    if is_root && !stack.is_empty() {
                        return err(t.line, t.column, "ROOT inside another joint");
                    }
                    if !is_root && top_joint.is_none() {
                        let why = if stack.is_empty() {
                            "JOINT outside any ROOT"
                        } else {
                            "JOINT inside an End Site"
                        };
                        return err(t.line, t.column, why);
                    }
                    // the name: the rest of the keyword's line, up to '{'
                    let mut k = i + 1;
                    let mut parts: Vec<&str> = Vec::new();
                    while k < toks.len() && toks[k].line == t.line && toks[k].text != "{" {
                        parts.push(&toks[k].text);
                        k += 1;
                    }
                    if parts.is_empty() {
                        return err(t.line, t.column, format!("{} without a name", t.text));
                    }
                    let name = parts.join(" ");
                    match toks.get(k) {
                        Some(b) if b.text == "{" => {}
                        Some(b) => {
                            return err(
                                b.line,
                                b.column,
                                format!(
                                    "expected '{{' after {} {name}, found '{}'",
                                    t.text, b.text
                                ),
                            )
                        }
                        None => {
                            return err(
                                motion.line,
                                motion.column,
                                format!("expected '{{' after {} {name}", t.text),
                            )
                        }
                    }
                    if !self.names.insert(name.clone()) {
                        self.warnings.push(Warning {
                            line: t.line,
                            message: format!("joint name '{name}' used twice"),
                        });
                    }
                    self.joints.push(Joint {
                        name,
                        parent: top_joint,
                        offset: [0.0; 3],
                        channels: Vec::new(),
                        channel_start: self.channels,
                    });
                    stack.push(Block::Joint(self.joints.len() - 1, false, false));
                    i = k + 1;
                }
                "End" => {
                    let Some(j) = top_joint else {
                        return err(t.line, t.column, "End Site outside a joint");
                    };
                    match toks.get(i + 1) {
                        Some(s) if s.text.eq_ignore_ascii_case("Site") => {}
                        _ => return err(t.line, t.column, "expected 'End Site'"),
                    }
                    // skip anything else on the line (some exporters name end sites)
                    let mut k = i + 2;
                    while k < toks.len() && toks[k].line == t.line && toks[k].text != "{" {
                        k += 1;
                    }
                    match toks.get(k) {
                        Some(b) if b.text == "{" => {}
                        Some(b) => {
                            return err(
                                b.line,
                                b.column,
                                format!("expected '{{' after End Site, found '{}'", b.text),
                            )
                        }
                        None => {
                            return err(motion.line, motion.column, "expected '{' after End Site")
                        }
                    }
                    self.end_sites.push(EndSite {
                        parent: j,
                        offset: [0.0; 3],
                    });
                    stack.push(Block::End(self.end_sites.len() - 1, false));
                    i = k + 1;
                }
                "OFFSET" => {
                    let o = [number(i + 1)?, number(i + 2)?, number(i + 3)?];
                    match stack.last_mut() {
                        Some(Block::Joint(j, seen, _)) => {
                            if *seen {
                                return err(t.line, t.column, "second OFFSET in one joint");
                            }
                            *seen = true;
                            self.joints[*j].offset = o;
                        }
                        Some(Block::End(e, seen)) => {
                            if *seen {
                                return err(t.line, t.column, "second OFFSET in one End Site");
                            }
                            *seen = true;
                            self.end_sites[*e].offset = o;
                        }
                        None => return err(t.line, t.column, "OFFSET outside a joint"),
                    }
                    i += 4;
                }
                "CHANNELS" => {
                    let Some(Block::Joint(j, _, seen)) = stack.last_mut() else {
                        return err(t.line, t.column, "CHANNELS outside a joint");
                    };
                    let j = *j;
                    if *seen {
                        return err(t.line, t.column, "second CHANNELS in one joint");
                    }
                    *seen = true;
                    if j + 1 != self.joints.len() {
                        // channels must precede child joints: their values come first in a frame
                        return err(t.line, t.column, "CHANNELS after a child joint");
                    }
                    let Some(nt) = toks.get(i + 1) else {
                        return err(motion.line, motion.column, "CHANNELS needs a count");
                    };
                    let n: usize = match nt.text.parse() {
                        Ok(n) if n <= MAX_CHANNELS => n,
                        _ => {
                            return err(
                                nt.line,
                                nt.column,
                                format!("CHANNELS count must be 0..=6, found '{}'", nt.text),
                            )
                        }
                    };
                    let mut chans = Vec::with_capacity(n);
                    for k in 0..n {
                        let Some(ct) = toks.get(i + 2 + k) else {
                            return err(
                                motion.line,
                                motion.column,
                                format!("CHANNELS {n} lists only {k} channels"),
                            );
                        };
                        let Some(c) = Channel::from_name(&ct.text) else {
                            return err(
                                ct.line,
                                ct.column,
                                format!(
                                    "unknown channel '{}' (expected X/Y/Z + position/rotation)",
                                    ct.text
                                ),
                            );
                        };
                        if chans.contains(&c) {
                            return err(
                                ct.line,
                                ct.column,
                                format!("channel {} listed twice", c.name()),
                            );
                        }
                        chans.push(c);
                    }
                    for _ in 0..n {
                        self.channel_joint.push(j);
                    }
                    self.channels += n;
                    self.joints[j].channels = chans;
                    i += 2 + n;
                }
                "}" => {
                    match stack.pop() {
                        Some(Block::Joint(j, seen, _)) if !seen => {
                            return err(
                                t.line,
                                t.column,
                                format!("joint '{}' has no OFFSET", self.joints[j].name),
                            )
                        }
                        Some(Block::End(_, false)) => {
                            return err(t.line, t.column, "End Site has no OFFSET")
                        }
                        Some(_) => {}
                        None => return err(t.line, t.column, "'}' without a matching '{'"),
                    }
                    i += 1;
                }
                other => {
                    let expected = match stack.last() {
                        None => "ROOT or MOTION",
                        Some(Block::Joint(..)) => "OFFSET, CHANNELS, JOINT, End Site or '}'",
                        Some(Block::End(..)) => "OFFSET or '}'",
                    };
                    return err(
                        t.line,
                        t.column,
                        format!("unexpected '{other}' (expected {expected})"),
                    );
                }
            }
        }
        if !stack.is_empty() {
            return err(
                motion.line,
                motion.column,
                format!(
                    "unbalanced braces: {} block(s) still open at MOTION",
                    stack.len()
                ),
            );
        }
        if self.joints.is_empty() {
            return err(motion.line, motion.column, "HIERARCHY has no ROOT joint");
        }
        Ok(())
    }

    fn meta_line(&mut self, line: &str) -> Result<(), BvhError> {
        let t = line.trim();
        if t.is_empty() {
            return Ok(());
        }
        let lower = t.to_ascii_lowercase();
        let value_of = |key_len: usize| -> (&str, usize) {
            let rest = &t[key_len..];
            let rest = rest.trim_start();
            let rest = rest.strip_prefix(':').unwrap_or(rest).trim();
            (rest, column_of(line, rest))
        };
        if lower.starts_with("frame time") {
            let (v, col) = value_of("frame time".len());
            match v.parse::<f64>() {
                Ok(dt) if dt.is_finite() && dt > 0.0 => self.frame_time = Some(dt),
                _ => {
                    return err(
                        self.line,
                        col,
                        format!("Frame Time must be a positive number of seconds, found '{v}'"),
                    )
                }
            }
        } else if lower.starts_with("frames") {
            let (v, col) = value_of("frames".len());
            match v.parse::<usize>() {
                Ok(n) => {
                    self.header_frames = Some(n);
                    self.motion
                        .reserve(n.saturating_mul(self.channels).min(MAX_RESERVE));
                }
                Err(_) => {
                    return err(
                        self.line,
                        col,
                        format!("Frames must be a whole number, found '{v}'"),
                    )
                }
            }
        } else {
            let what = if self.header_frames.is_none() {
                "Frames: N"
            } else {
                "Frame Time: seconds"
            };
            return err(
                self.line,
                column_of(line, t),
                format!(
                    "expected '{what}' after MOTION, found '{}'",
                    t.chars().take(40).collect::<String>()
                ),
            );
        }
        if self.header_frames.is_some() && self.frame_time.is_some() {
            self.phase = Phase::Data;
        }
        Ok(())
    }

    fn data_line(&mut self, line: &str) -> Result<(), BvhError> {
        let c = self.channels;
        let mut vals = line.split_ascii_whitespace();
        let Some(first) = vals.next() else {
            return Ok(()); // blank line
        };
        if let Some((l, found)) = self.short_line {
            return err(
                l,
                1,
                format!("data line has {found} values, expected {c} (one per channel)"),
            );
        }
        let n = self.header_frames.unwrap_or(0);
        if self.frames >= n {
            // more data than the header says: keep what the header says
            match &mut self.extra {
                Some((_, count)) => *count += 1,
                None => self.extra = Some((self.line, 1)),
            }
            return Ok(());
        }
        let start = self.motion.len();
        let mut count = 0usize;
        for tok in std::iter::once(first).chain(vals) {
            if count == c {
                self.motion.truncate(start);
                return err(
                    self.line,
                    column_of(line, tok),
                    format!("data line has more than {c} values (one per channel)"),
                );
            }
            let v: f64 = match tok.parse() {
                Ok(v) => v,
                Err(_) => {
                    self.motion.truncate(start);
                    return err(
                        self.line,
                        column_of(line, tok),
                        format!("expected a number, found '{tok}'"),
                    );
                }
            };
            if !v.is_finite() {
                self.motion.truncate(start);
                let j = &self.joints[self.channel_joint[count]];
                let ch = j.channels[count - j.channel_start];
                return err(
                    self.line,
                    column_of(line, tok),
                    format!(
                        "non-finite value '{tok}' at frame {}, joint '{}', channel {}",
                        self.frames,
                        j.name,
                        ch.name()
                    ),
                );
            }
            self.motion.push(v);
            count += 1;
        }
        if count < c {
            self.motion.truncate(start);
            self.short_line = Some((self.line, count));
            return Ok(());
        }
        self.frames += 1;
        Ok(())
    }
}
