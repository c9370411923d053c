//! Physically meaningful ranges of user-given quantities, checked where they
//! enter (scene files, command-line flags) so that nothing downstream meets a
//! value that only makes the solvers loop, overflow or allocate without bound.
//!
//! The bounds are generous: each lies orders of magnitude beyond anything the
//! shipped robots and scenes use, and well inside the range where ṡ², torques
//! and allowed moments stay representable for the convex solver.

/// Smallest speed or acceleration limit (m/s, rad/s, m/s², rad/s²): 1e-9.
/// A slower limit only produces plans of ~10⁹ s (32 years) and more.
pub const MIN_RATE_LIMIT: f64 = 1e-9;
/// Largest speed or acceleration limit (m/s, rad/s, m/s², rad/s²): 1e6.
pub const MAX_RATE_LIMIT: f64 = 1e6;
/// Largest payload mass (kg): 1e5, a hundred times the heaviest shipped
/// scene (the 1000 kg space7 transport). The run time grows with the plan's
/// duration (samples × dynamics at every post-check): the space7 sweep with
/// 1e5 kg is a 615 s plan that takes ~19 s in a debug build, with 1e6 kg it
/// ran for minutes; and beyond ~1e4 kg the convex solver fails numerically
/// (reachability takes over).
pub const MAX_PAYLOAD_KG: f64 = 1e5;
/// Largest mass of one URDF link (kg): the payload bound. A mutated URDF
/// link of 2.1e9 kg made `popup retime`'s flexible check run 286 s and
/// take 4.5 GB before its error (mutation seed 7, case 9919).
pub const MAX_LINK_MASS_KG: f64 = 1e5;
/// Largest principal moment of a URDF link's inertia (kg·m²): 1e5 kg at a
/// radius of ~3 m.
pub const MAX_LINK_INERTIA: f64 = 1e6;
/// Smallest inflation (gauge) pressure (Pa): 1 Pa, far below any tube that
/// holds its shape. A link at 1e-300 Pa (mutation seed 7, case 7544) made
/// the time scaling run 195 s on subnormal numbers before the flexible check.
pub const MIN_PRESSURE_PA: f64 = 1.0;
/// Largest inflation (gauge) pressure (Pa): 1e7 (100 bar), ~100× the shipped
/// links' nominal pressures and far beyond any fabric tube's burst pressure.
pub const MAX_PRESSURE_PA: f64 = 1e7;
/// Largest gravity magnitude per component (m/s²): 1e3 (~100 g).
pub const MAX_GRAVITY: f64 = 1e3;
/// Largest safety factor on the wrinkling moment: 1e3.
pub const MAX_SAFETY_FACTOR: f64 = 1e3;
/// Largest magnitude of a position coordinate in a scene (m): 1e3 (1 km).
/// The shipped scenes stay within 30 m; Cartesian paths are cut into steps
/// whose number grows with the distance (a goal at 8e7 m asked for 4 GiB).
pub const MAX_POSITION_M: f64 = 1e3;
/// Smallest edge, radius or length of a scene body's shape (m): 1e-4 (0.1 mm).
/// Thinner shapes are degenerate for the collision queries (parry's EPA).
pub const MIN_SHAPE_EXTENT_M: f64 = 1e-4;
/// Largest edge, radius or length of a scene body's shape (m): 1e3 (1 km).
pub const MAX_SHAPE_EXTENT_M: f64 = 1e3;

/// `v` for a message: plain where that is short (0.5, 120, 6000), in
/// exponent form where plain would run to many digits (1e308, 1e-9).
pub fn shown(v: f64) -> String {
    let a = v.abs();
    if v != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod shown_tests {
    #[test]
    fn extreme_values_are_short() {
        assert_eq!(super::shown(1e308), "1e308");
        assert_eq!(super::shown(1e-9), "1e-9");
        assert_eq!(super::shown(-2.5e-300), "-2.5e-300");
        assert_eq!(super::shown(6000.0), "6000");
        assert_eq!(super::shown(0.5), "0.5");
        assert_eq!(super::shown(0.0), "0");
        assert_eq!(super::shown(f64::NAN), "NaN");
    }
}
