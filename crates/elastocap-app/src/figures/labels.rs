//! The paper's symbols (in the plot crate's markup: mathematics in `$…$`)
//! and the line styles shared by the figures.

use elastocap_plot::{Color, Dash, Style};

pub const THETA_D: &str = "$θ_d$";
pub const THETA_WM: &str = "$θ_{wm}$";
pub const THETA_DM: &str = "$θ_{dm}$";
pub const T_WM: &str = "$T̄_{wm}$";
pub const T_DM: &str = "$T̄_{dm}$";
pub const T0: &str = "$T̄_0$";
pub const V: &str = "$V̄$";
pub const A: &str = "$ā$";
pub const ANGLES: &str = "$θ_d$, $θ_{wm}$, $θ_{dm}$ (deg)";
pub const TENSIONS: &str = "$T̄_{wm}$, $T̄_{dm}$";
pub const TENSIONS_OVER_T0: &str = "$T̄_{wm}/T̄_0$, $T̄_{dm}/T̄_0$";

/// A number as the paper prints it (shortest text, at most 12 digits), true minus.
pub fn num(x: f64) -> String {
    elastocap_model::error::Num(x).to_string()
}

/// A number with `d` decimals, a true minus sign and no negative zero.
pub fn fixed(x: f64, d: usize) -> String {
    let s = format!("{x:.d$}");
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    let s = if zero {
        s.trim_start_matches('-').to_string()
    } else {
        s
    };
    s.replace('-', "\u{2212}")
}

/// The paper's dash convention for a family of curves (Fig 10: solid,
/// dashed, dash-dot, dotted).
pub const DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted];

/// A line of dash `k` (cycling) and grey level `grey` in grey print
/// (palette colour `k` in colour figures).
pub fn line(k: usize, grey: f64) -> Style {
    Style::line(DASHES[k % DASHES.len()], grey, 1.0).with_color(Color::Series { index: k, grey })
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_negative_zero() {
        assert_eq!(super::fixed(-0.001, 1), "0.0");
        assert_eq!(super::fixed(-1.25, 1), "\u{2212}1.2");
    }
}
