//! The HIERARCHY section: from the header's tokens to the joints and end sites, one keyword
//! at a time with an explicit stack of the open blocks (deep nesting cannot overflow). Every
//! error points at the token it is about, or at `MOTION` when the section stops too early.

use super::stream::BvhStream;
use super::{err, BvhError, Channel, EndSite, Joint, Tok, Warning};

/// Most channels one joint may have (3 positions + 3 rotations).
const MAX_CHANNELS: usize = 6;

/// An open block: a joint or an end site (its index), with whether its OFFSET (and, for a
/// joint, its CHANNELS) was seen.
enum Block {
    Joint {
        index: usize,
        offset: bool,
        channels: bool,
    },
    End {
        index: usize,
        offset: bool,
    },
}

/// The header tokens being read (`toks[0]` is `HIERARCHY`) and the blocks still open.
struct Reader<'t> {
    toks: &'t [Tok],
    /// The `MOTION` keyword: where "the section stops too early" errors point.
    motion: &'t Tok,
    /// The next token.
    i: usize,
    stack: Vec<Block>,
}

impl Reader<'_> {
    /// An error at the `MOTION` keyword: the section stopped before what `message` expects.
    fn ends_early<T>(&self, message: impl Into<String>) -> Result<T, BvhError> {
        err(self.motion.line, self.motion.column, message)
    }

    /// The joint of the innermost open block, if that block is a joint.
    fn top_joint(&self) -> Option<usize> {
        match self.stack.last() {
            Some(Block::Joint { index, .. }) => Some(*index),
            _ => None,
        }
    }

    /// The first token from `from` on that is `{` or on another line than `line`.
    fn end_of_line(&self, from: usize, line: usize) -> usize {
        let mut k = from;
        while k < self.toks.len() && self.toks[k].line == line && self.toks[k].text != "{" {
            k += 1;
        }
        k
    }

    /// The `{` at token `k` that opens the block of `what` (`ROOT Hips`, `End Site`).
    fn open_brace(&self, k: usize, what: &str) -> Result<(), BvhError> {
        match self.toks.get(k) {
            Some(b) if b.text == "{" => Ok(()),
            Some(b) => err(
                b.line,
                b.column,
                format!("expected '{{' after {what}, found '{}'", b.text),
            ),
            None => self.ends_early(format!("expected '{{' after {what}")),
        }
    }

    /// Token `i` as one OFFSET value (finite).
    fn number(&self, i: usize) -> Result<f64, BvhError> {
        let Some(t) = self.toks.get(i) else {
            return self.ends_early("OFFSET needs 3 numbers");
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
    }

    /// The `n` channel names of a CHANNELS line, from token `from` on: known, each once.
    fn channel_list(&self, from: usize, n: usize) -> Result<Vec<Channel>, BvhError> {
        let mut chans = Vec::with_capacity(n);
        for k in 0..n {
            let Some(ct) = self.toks.get(from + k) else {
                return self.ends_early(format!("CHANNELS {n} lists only {k} channels"));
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
        Ok(chans)
    }

    /// A token that no keyword of the innermost block takes.
    fn unexpected<T>(&self, t: &Tok) -> Result<T, BvhError> {
        let expected = match self.stack.last() {
            None => "ROOT or MOTION",
            Some(Block::Joint { .. }) => "OFFSET, CHANNELS, JOINT, End Site or '}'",
            Some(Block::End { .. }) => "OFFSET or '}'",
        };
        err(
            t.line,
            t.column,
            format!("unexpected '{}' (expected {expected})", t.text),
        )
    }
}

impl BvhStream {
    /// Builds the joints from the header tokens (iteratively: deep nesting cannot overflow).
    pub(super) fn hierarchy(&mut self, motion: &Tok) -> Result<(), BvhError> {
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
        let mut r = Reader {
            toks: &toks,
            motion,
            i: 1,
            stack: Vec::new(),
        };
        while let Some(t) = toks.get(r.i) {
            match t.text.as_str() {
                "ROOT" | "JOINT" => self.joint_header(&mut r, t)?,
                "End" => self.end_site(&mut r, t)?,
                "OFFSET" => self.offset(&mut r, t)?,
                "CHANNELS" => self.channels(&mut r, t)?,
                "}" => self.close_block(&mut r, t)?,
                _ => return r.unexpected(t),
            }
        }
        if !r.stack.is_empty() {
            return r.ends_early(format!(
                "unbalanced braces: {} block(s) still open at MOTION",
                r.stack.len()
            ));
        }
        if self.joints.is_empty() {
            return r.ends_early("HIERARCHY has no ROOT joint");
        }
        Ok(())
    }

    /// `ROOT name {` or `JOINT name {` (the name: the rest of the keyword's line, up to `{`)
    /// opens a joint; a name used twice gets a warning.
    fn joint_header(&mut self, r: &mut Reader, t: &Tok) -> Result<(), BvhError> {
        let top_joint = r.top_joint();
        let is_root = t.text == "ROOT";
        if is_root && !r.stack.is_empty() {
            return err(t.line, t.column, "ROOT inside another joint");
        }
        if !is_root && top_joint.is_none() {
            let why = if r.stack.is_empty() {
                "JOINT outside any ROOT"
            } else {
                "JOINT inside an End Site"
            };
            return err(t.line, t.column, why);
        }
        let k = r.end_of_line(r.i + 1, t.line);
        let parts: Vec<&str> = r.toks[r.i + 1..k].iter().map(|p| p.text.as_str()).collect();
        if parts.is_empty() {
            return err(t.line, t.column, format!("{} without a name", t.text));
        }
        let name = parts.join(" ");
        r.open_brace(k, &format!("{} {name}", t.text))?;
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
        r.stack.push(Block::Joint {
            index: self.joints.len() - 1,
            offset: false,
            channels: false,
        });
        r.i = k + 1;
        Ok(())
    }

    /// `End Site {` inside a joint opens an end site (anything else on the line is skipped:
    /// some exporters name end sites).
    fn end_site(&mut self, r: &mut Reader, t: &Tok) -> Result<(), BvhError> {
        let Some(j) = r.top_joint() else {
            return err(t.line, t.column, "End Site outside a joint");
        };
        match r.toks.get(r.i + 1) {
            Some(s) if s.text.eq_ignore_ascii_case("Site") => {}
            _ => return err(t.line, t.column, "expected 'End Site'"),
        }
        let k = r.end_of_line(r.i + 2, t.line);
        r.open_brace(k, "End Site")?;
        self.end_sites.push(EndSite {
            parent: j,
            offset: [0.0; 3],
        });
        r.stack.push(Block::End {
            index: self.end_sites.len() - 1,
            offset: false,
        });
        r.i = k + 1;
        Ok(())
    }

    /// `OFFSET x y z`: the position of the innermost block, once per block.
    fn offset(&mut self, r: &mut Reader, t: &Tok) -> Result<(), BvhError> {
        let o = [r.number(r.i + 1)?, r.number(r.i + 2)?, r.number(r.i + 3)?];
        match r.stack.last_mut() {
            Some(Block::Joint { index, offset, .. }) => {
                if *offset {
                    return err(t.line, t.column, "second OFFSET in one joint");
                }
                *offset = true;
                self.joints[*index].offset = o;
            }
            Some(Block::End { index, offset }) => {
                if *offset {
                    return err(t.line, t.column, "second OFFSET in one End Site");
                }
                *offset = true;
                self.end_sites[*index].offset = o;
            }
            None => return err(t.line, t.column, "OFFSET outside a joint"),
        }
        r.i += 4;
        Ok(())
    }

    /// `CHANNELS n c₁ … cₙ`: the channels of the innermost joint, once, before its child
    /// joints (their values come first in a frame).
    fn channels(&mut self, r: &mut Reader, t: &Tok) -> Result<(), BvhError> {
        let Some(Block::Joint {
            index,
            channels: seen,
            ..
        }) = r.stack.last_mut()
        else {
            return err(t.line, t.column, "CHANNELS outside a joint");
        };
        let j = *index;
        if *seen {
            return err(t.line, t.column, "second CHANNELS in one joint");
        }
        *seen = true;
        if j + 1 != self.joints.len() {
            return err(t.line, t.column, "CHANNELS after a child joint");
        }
        let Some(nt) = r.toks.get(r.i + 1) else {
            return r.ends_early("CHANNELS needs a count");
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
        let chans = r.channel_list(r.i + 2, n)?;
        for _ in 0..n {
            self.channel_joint.push(j);
        }
        self.channels += n;
        self.joints[j].channels = chans;
        r.i += 2 + n;
        Ok(())
    }

    /// `}` closes the innermost block, which must have had its OFFSET.
    fn close_block(&self, r: &mut Reader, t: &Tok) -> Result<(), BvhError> {
        match r.stack.pop() {
            Some(Block::Joint {
                index,
                offset: false,
                ..
            }) => {
                return err(
                    t.line,
                    t.column,
                    format!("joint '{}' has no OFFSET", self.joints[index].name),
                )
            }
            Some(Block::End { offset: false, .. }) => {
                return err(t.line, t.column, "End Site has no OFFSET")
            }
            Some(_) => {}
            None => return err(t.line, t.column, "'}' without a matching '{'"),
        }
        r.i += 1;
        Ok(())
    }
}
