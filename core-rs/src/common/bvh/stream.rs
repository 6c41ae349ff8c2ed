//! The streaming parser: text in chunks of any size, cut into lines; header lines into
//! tokens until `MOTION` (then the HIERARCHY section is read, `hierarchy.rs`), the MOTION
//! header (`Frames:`, `Frame Time:`), then one frame per data line.

use super::{err, Bvh, BvhError, EndSite, Joint, Tok, Warning};

/// Most frames × channels reserved up front from the header's count (a bogus `Frames:` must
/// not allocate gigabytes before any data is read).
const MAX_RESERVE: usize = 1 << 22;

/// Where the parser is in the file.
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
    pub(super) toks: Vec<Tok>,
    /// Joint names seen (duplicates get a warning).
    pub(super) names: std::collections::HashSet<String>,
    pub(super) joints: Vec<Joint>,
    pub(super) end_sites: Vec<EndSite>,
    pub(super) channels: usize,
    /// Joint of each channel (for messages).
    pub(super) channel_joint: Vec<usize>,
    header_frames: Option<usize>,
    frame_time: Option<f64>,
    motion: Vec<f64>,
    frames: usize,
    /// A data line with too few values: an error if more data follows, a dropped last
    /// frame if it ends the file. (line, values found)
    short_line: Option<(usize, usize)>,
    /// First extra data line after the header's frame count, and how many there were.
    extra: Option<(usize, usize)>,
    pub(super) warnings: Vec<Warning>,
    /// Accept a file without frame lines ([`parse_hierarchy`](super::parse_hierarchy)).
    pub(super) allow_empty: bool,
}

impl Default for BvhStream {
    fn default() -> Self {
        Self::new()
    }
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
