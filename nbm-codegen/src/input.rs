//! Parsing the macro input: `vis struct Name = "file.yaml";` or `vis struct Name { de: [...], mve: [...] }`.
//!
//! Inline matrices keep the span of every entry and row so that descriptor errors point at the
//! offending token.

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{bracketed, Expr, Ident, LitStr, Token, Visibility};

pub struct Input {
    pub vis: Visibility,
    pub name: Ident,
    pub source: Source,
}

pub enum Source {
    File(LitStr),
    Inline(Inline),
}

/// An integer matrix written as nested brackets, with the span of each part.
pub struct SpannedMatrix {
    pub span: Span,
    pub rows: Vec<SpannedRow>,
}

pub struct SpannedRow {
    pub span: Span,
    pub entries: Vec<(i64, Span)>,
}

impl SpannedMatrix {
    pub fn values(&self) -> Vec<Vec<i64>> {
        self.rows
            .iter()
            .map(|row| row.entries.iter().map(|(v, _)| *v).collect())
            .collect()
    }
}

pub struct Inline {
    pub brace: Span,
    pub de: Option<SpannedMatrix>,
    pub mve: Option<SpannedMatrix>,
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let vis: Visibility = input.parse()?;
        input.parse::<Token![struct]>()?;
        let name: Ident = input.parse()?;
        let source = if input.peek(Token![=]) {
            input.parse::<Token![=]>()?;
            let path: LitStr = input.parse()?;
            if input.peek(Token![;]) {
                input.parse::<Token![;]>()?;
            }
            Source::File(path)
        } else if input.peek(syn::token::Brace) {
            let content;
            let brace = syn::braced!(content in input);
            Source::Inline(parse_inline(&content, brace.span.join())?)
        } else {
            return Err(input.error(
                "expected `= \"path/to/model.yaml\";` or `{ de: [[...], ...] }` after the struct name",
            ));
        };
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the model descriptor"));
        }
        Ok(Input { vis, name, source })
    }
}

fn parse_inline(content: ParseStream, brace: Span) -> syn::Result<Inline> {
    let mut inline = Inline {
        brace,
        de: None,
        mve: None,
    };
    while !content.is_empty() {
        let key: Ident = content.parse()?;
        content.parse::<Token![:]>()?;
        let slot = match key.to_string().as_str() {
            "de" => &mut inline.de,
            "mve" => &mut inline.mve,
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown key `{other}`: an inline descriptor has `de` and optionally `mve` (parameters go in a YAML file or are given at run time)"),
                ))
            }
        };
        if slot.is_some() {
            return Err(syn::Error::new(
                key.span(),
                format!("`{key}` is given twice"),
            ));
        }
        *slot = Some(parse_matrix(content, &key.to_string())?);
        if !content.is_empty() {
            content.parse::<Token![,]>()?;
        }
    }
    Ok(inline)
}

fn parse_matrix(input: ParseStream, what: &str) -> syn::Result<SpannedMatrix> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!(
            "`{what}` must be a matrix of non-negative integers, e.g. [[1, 1], [0, 1], [0, 0]]"
        )));
    }
    let content;
    let bracket = bracketed!(content in input);
    let mut rows = Vec::new();
    while !content.is_empty() {
        if !content.peek(syn::token::Bracket) {
            return Err(content.error(format!(
                "each row of `{what}` must be a list in brackets, e.g. [1, 1, 0]"
            )));
        }
        let row;
        let row_bracket = bracketed!(row in content);
        let exprs: Punctuated<Expr, Token![,]> = row.parse_terminated(Expr::parse, Token![,])?;
        let mut entries = Vec::new();
        for expr in exprs {
            entries.push((entry_value(&expr, what)?, expr.span()));
        }
        rows.push(SpannedRow {
            span: row_bracket.span.join(),
            entries,
        });
        if !content.is_empty() {
            content.parse::<Token![,]>()?;
        }
    }
    Ok(SpannedMatrix {
        span: bracket.span.join(),
        rows,
    })
}

/// An integer literal, possibly negated (negative entries are reported by the DE rules).
fn entry_value(expr: &Expr, what: &str) -> syn::Result<i64> {
    let not_integer = || {
        syn::Error::new(
            expr.span(),
            format!("entries of `{what}` must be integer literals (element counts), e.g. 0, 1, 2"),
        )
    };
    match expr {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(int),
            ..
        }) => int.base10_parse::<i64>().map_err(|_| not_integer()),
        Expr::Unary(syn::ExprUnary {
            op: syn::UnOp::Neg(_),
            expr: inner,
            ..
        }) => entry_value(inner, what).map(|v| -v),
        _ => Err(not_integer()),
    }
}
