//! One linear pass over a descriptor's text before the YAML parser sees it, for what the parser
//! would accept silently or only at a cost that grows with the square of the input: tags
//! (`!!binary 0.5` would be read as 0.5), nesting deeper than [`MAX_NESTING_DEPTH`] (the parser
//! rescans its open levels at every token) and numbers beyond the range of an f64 (`1e309`
//! would be read as infinity).
//!
//! It lexes just enough YAML for that: comments, quoted scalars, block scalars, flow brackets,
//! the block indicators `- `, `? `, `: ` and the indentation of block collections. It does not
//! judge the syntax; whatever it lets through, the parser does.

use crate::limits::{MAX_NESTING_DEPTH, MAX_REPORTED_ERRORS};
use crate::yaml::SourceError;

/// The tags, over-deep nesting and overflowing numbers of `src`, each at its 1-based line and
/// column (in characters, as the parser counts). Stops at the first over-deep level.
pub(crate) fn prescan(src: &str) -> Vec<SourceError> {
    let mut scanner = Scanner::default();
    let mut chars: Vec<char> = Vec::new();
    for (number, line) in src.split('\n').enumerate() {
        chars.clear();
        chars.extend(line.strip_suffix('\r').unwrap_or(line).chars());
        if scanner.line(number + 1, &chars).is_err() {
            break;
        }
    }
    scanner.errors
}

/// A quoted scalar still open at the end of a line.
#[derive(Clone, Copy, PartialEq)]
enum Quote {
    Single,
    Double,
}

#[derive(Default)]
struct Scanner {
    errors: Vec<SourceError>,
    /// Open `[` and `{`.
    flow: usize,
    /// The columns that open block collections, innermost last.
    indents: Vec<usize>,
    /// Whether the next token starts a node (where a tag, an anchor or a quote may stand).
    node_start: bool,
    quote: Option<Quote>,
    /// The indentation of the line that opened a block scalar (`|` or `>`): its content is the
    /// lines indented deeper.
    block_scalar: Option<usize>,
}

/// The scan stopped: the nesting is too deep to go on.
struct TooDeep;

impl Scanner {
    fn error(&mut self, line: usize, column: usize, message: String) {
        if self.errors.len() < MAX_REPORTED_ERRORS {
            self.errors.push(SourceError {
                line,
                column: column + 1,
                message,
            });
        }
    }

    fn depth(&self) -> usize {
        self.flow + self.indents.len()
    }

    fn deeper(&mut self, line: usize, column: usize) -> Result<(), TooDeep> {
        if self.depth() <= MAX_NESTING_DEPTH {
            return Ok(());
        }
        self.error(
            line,
            column,
            format!(
                "lists and mappings nest more than {MAX_NESTING_DEPTH} levels deep here; a \
                 descriptor needs at most 8"
            ),
        );
        Err(TooDeep)
    }

    fn line(&mut self, number: usize, chars: &[char]) -> Result<(), TooDeep> {
        let indentation = chars.iter().take_while(|&&c| c == ' ').count();
        let blank = chars[indentation..].iter().all(|c| c.is_whitespace());
        if let Some(parent) = self.block_scalar {
            if blank || indentation > parent {
                return Ok(());
            }
            self.block_scalar = None;
        }
        let mut i = 0;
        if self.quote.is_none() && self.flow == 0 {
            if blank || chars[indentation] == '#' || chars[0] == '%' {
                return Ok(());
            }
            while self.indents.last().is_some_and(|&open| open > indentation) {
                self.indents.pop();
            }
            if self.indents.last().is_none_or(|&open| open < indentation) {
                self.indents.push(indentation);
                self.deeper(number, indentation)?;
            }
            i = indentation;
            self.node_start = true;
            if chars.starts_with(&['-', '-', '-']) || chars.starts_with(&['.', '.', '.']) {
                i = 3;
            }
        }
        while i < chars.len() {
            let c = chars[i];
            let next = chars.get(i + 1).copied();
            let ends_token = |c: Option<char>| c.is_none_or(|c| c == ' ' || c == '\t');
            if let Some(quote) = self.quote {
                match (quote, c) {
                    (Quote::Single, '\'') if next == Some('\'') => i += 1,
                    (Quote::Double, '\\') => i += 1,
                    (Quote::Single, '\'') | (Quote::Double, '"') => self.quote = None,
                    _ => {}
                }
                i += 1;
                continue;
            }
            let after_space = i == 0 || chars[i - 1] == ' ' || chars[i - 1] == '\t';
            match c {
                ' ' | '\t' => {}
                '#' if after_space => return Ok(()),
                '[' | '{' => {
                    self.flow += 1;
                    self.deeper(number, i)?;
                    self.node_start = true;
                }
                ']' | '}' => {
                    self.flow = self.flow.saturating_sub(1);
                    self.node_start = false;
                }
                ',' if self.flow > 0 => self.node_start = true,
                ':' if ends_token(next) || (self.flow > 0 && next.is_some_and(is_flow)) => {
                    self.node_start = true
                }
                '-' | '?' if self.node_start && self.flow == 0 && ends_token(next) => {
                    // What follows is a block node one level in, at a deeper column.
                    self.indents.push(i + 1);
                    self.deeper(number, i)?;
                }
                '!' if self.node_start => {
                    let tag = token(chars, i);
                    self.error(
                        number,
                        i,
                        format!(
                            "the tag `{tag}`: tags are not part of the descriptor format; write \
                             the value alone (a number, a name, a list or a mapping)"
                        ),
                    );
                    i += tag.chars().count();
                    continue;
                }
                '&' if self.node_start => {
                    i += token(chars, i).chars().count();
                    continue;
                }
                '\'' if self.node_start => {
                    self.quote = Some(Quote::Single);
                    self.node_start = false;
                }
                '"' if self.node_start => {
                    self.quote = Some(Quote::Double);
                    self.node_start = false;
                }
                '|' | '>' if self.node_start && self.flow == 0 => {
                    self.block_scalar = Some(indentation);
                    return Ok(());
                }
                _ if self.node_start => {
                    // A plain scalar (or an alias): to the end of its token.
                    let scalar = plain(chars, i, self.flow > 0);
                    self.number(number, i, &scalar);
                    self.node_start = false;
                    i += scalar.chars().count();
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        Ok(())
    }

    /// A plain scalar that reads as a number too large for an f64 (infinity is written `.inf`).
    fn number(&mut self, line: usize, column: usize, scalar: &str) {
        let looks_numeric = scalar.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c));
        if looks_numeric && scalar.parse::<f64>().is_ok_and(f64::is_infinite) {
            self.error(
                line,
                column,
                format!(
                    "{scalar} is beyond the range of a 64-bit float (about ±1.8e308); no \
                     parameter is anywhere near it (docs/model.md, \"Limits\")"
                ),
            );
        }
    }
}

fn is_flow(c: char) -> bool {
    matches!(c, ',' | '[' | ']' | '{' | '}')
}

/// The token at `start`: up to the next space, tab or end of line.
fn token(chars: &[char], start: usize) -> String {
    chars[start..]
        .iter()
        .take_while(|&&c| c != ' ' && c != '\t')
        .collect()
}

/// The plain scalar at `start` on its line: up to `: `, ` #` or the end of the line, and in flow
/// context up to a flow indicator.
fn plain(chars: &[char], start: usize, flow: bool) -> String {
    let mut end = start;
    while end < chars.len() {
        let c = chars[end];
        let next = chars.get(end + 1).copied();
        if c == ':' && next.is_none_or(|n| n == ' ' || n == '\t' || (flow && is_flow(n))) {
            break;
        }
        if c == '#' && end > start && matches!(chars[end - 1], ' ' | '\t') {
            break;
        }
        if flow && is_flow(c) {
            break;
        }
        end += 1;
    }
    chars[start..end]
        .iter()
        .collect::<String>()
        .trim_end()
        .to_string()
}
