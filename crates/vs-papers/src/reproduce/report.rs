//! A small Markdown writer for the reproduction report: headings, paragraphs, tables, figures,
//! and number formatting.

use std::fmt::Write as _;

use num_complex::Complex64;

/// The report under construction.
#[derive(Debug, Default)]
pub struct Report {
    text: String,
}

impl Report {
    /// A heading of the given level (1 = `#`).
    pub fn heading(&mut self, level: usize, title: &str) {
        let _ = writeln!(self.text, "\n{} {title}\n", "#".repeat(level.clamp(1, 6)));
    }

    /// A paragraph.
    pub fn para(&mut self, text: &str) {
        let _ = writeln!(self.text, "{}\n", text.trim());
    }

    /// A table with a header row.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        let _ = writeln!(self.text, "| {} |", header.join(" | "));
        let _ = writeln!(
            self.text,
            "|{}|",
            header.iter().map(|_| " --- ").collect::<Vec<_>>().join("|")
        );
        for row in rows {
            let _ = writeln!(self.text, "| {} |", row.join(" | "));
        }
        self.text.push('\n');
    }

    /// An embedded figure (path relative to the report).
    pub fn figure(&mut self, path: &str, caption: &str) {
        let _ = writeln!(self.text, "![{caption}]({path})\n\n*{caption}*\n");
    }

    /// A fenced code block.
    pub fn code(&mut self, text: &str) {
        let _ = writeln!(self.text, "```text\n{}\n```\n", text.trim_end());
    }

    /// The Markdown text.
    pub fn into_string(self) -> String {
        self.text
    }
}

/// A number with `digits` significant digits, in plain or scientific notation as suits it.
pub fn num(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    if x.fract() == 0.0 && x.abs() < 1e6 {
        return format!("{x:.0}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{:.*e}", digits.saturating_sub(1), x)
    }
}

/// A complex number, `a ± bj`, or just `a` when real.
pub fn complex(z: Complex64, digits: usize) -> String {
    if z.im.abs() <= 1e-12 * (1.0 + z.re.abs()) {
        num(z.re, digits)
    } else if z.im > 0.0 {
        format!("{} + {}j", num(z.re, digits), num(z.im, digits))
    } else {
        format!("{} − {}j", num(z.re, digits), num(-z.im, digits))
    }
}

/// A list of complex numbers.
pub fn complex_list(zs: &[Complex64], digits: usize) -> String {
    zs.iter()
        .map(|z| complex(*z, digits))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A matrix as rows of numbers in a code block.
pub fn matrix(m: faer::MatRef<'_, f64>, digits: usize) -> String {
    let mut out = String::new();
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:>12}", num(m[(i, j)], digits)))
            .collect();
        let _ = writeln!(out, "[{} ]", row.join(""));
    }
    out
}
