//! SI names and values of a fit on a scene with `[units]`: the `[free]`
//! keys with a unit suffix (bounds read in SI and converted in), and the
//! estimates, standard errors and length residuals converted out, beside
//! the nondimensional ones (as the forward report gives `volume_ul`,
//! `pretension_n_m`, ...). Scales: lengths by r0, tensions by gamma,
//! volumes by r0^3 (units.rs); alpha0 = mu t0 / gamma (3.5b) is mu t0 in N/m.

use elastocap_model::units::Units;
use elastocap_model::Parameter;

/// The SI field of a parameter: (suffixed dotted name, unit); `None` for
/// the Young angle (degrees in both) and omega2 (a pure number).
pub fn field(p: Parameter) -> Option<(&'static str, &'static str)> {
    Some(match p {
        Parameter::Volume => ("drop.volume_ul", "uL"),
        Parameter::Pretension => ("membrane.pretension_n_m", "N/m"),
        Parameter::GammaSv => ("surface.gamma_sv_n_m", "N/m"),
        Parameter::GammaSl => ("surface.gamma_sl_n_m", "N/m"),
        Parameter::Alpha0 => ("membrane.mu_t0_n_m", "N/m"),
        Parameter::YoungAngleDeg | Parameter::Omega2 => return None,
    })
}

/// The parameter an SI `[free]` name stands for.
pub fn parameter(name: &str) -> Option<Parameter> {
    Parameter::ALL
        .into_iter()
        .find(|&p| field(p).is_some_and(|(f, _)| f == name))
}

/// A nondimensional value of `p` in SI (identity without an SI field).
pub fn to_si(u: &Units, p: Parameter, v: f64) -> f64 {
    match p {
        Parameter::Volume => u.volume_ul(v),
        Parameter::YoungAngleDeg | Parameter::Omega2 => v,
        _ => u.tension_n_m(v),
    }
}

/// An SI value of `p`, nondimensional (identity without an SI field).
pub fn from_si(u: &Units, p: Parameter, v: f64) -> f64 {
    match p {
        Parameter::Volume => u.volume_from_ul(v),
        Parameter::YoungAngleDeg | Parameter::Omega2 => v,
        _ => u.tension_from_n_m(v),
    }
}

/// An unknown's name in SI: `"surface.gamma_sv[2]"` ->
/// `"surface.gamma_sv_n_m[2]"` (the name itself without an SI field).
pub fn name(unknown: &str, p: Parameter) -> String {
    let Some((f, _)) = field(p) else {
        return unknown.to_string();
    };
    match unknown.split_once('[') {
        Some((_, rest)) => format!("{f}[{rest}"),
        None => f.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_values_round_trip() {
        let u = Units::new(0.005, 0.072, Some(997.0), 9.81);
        for p in Parameter::ALL {
            if let Some((f, _)) = field(p) {
                assert_eq!(parameter(f), Some(p));
                assert_eq!(name(p.field(), p), f);
                assert_eq!(name(&format!("{}[3]", p.field()), p), format!("{f}[3]"));
            } else {
                assert_eq!(name(p.field(), p), p.field());
            }
            for v in [1e-6, 0.0203, 0.1, 1.5, 7.0, 3e4] {
                let back = to_si(&u, p, from_si(&u, p, v));
                assert!(
                    (back - v).abs() <= 2.0 * f64::EPSILON * v,
                    "{p:?} {v}: {back}"
                );
            }
        }
        assert_eq!(parameter("surface.gamma_sv"), None);
        assert_eq!(to_si(&u, Parameter::GammaSv, 0.5), 0.036);
    }
}
