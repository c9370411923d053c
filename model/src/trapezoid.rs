//! The thesis' trapezoidal velocity law (Eqs. 4.11, 4.13, 4.15), shared by
//! the planner (the "thesis law duration" baseline) and the verifier (the
//! visual-servo capture's desired velocities and the capture time budget).

/// Speed commanded by the trapezoidal law, Eq. (4.11) (and Eqs. 4.13, 4.15):
/// `min(a₀t, v₀, √(2a₀‖d‖))`, with `t ≥ 0` the time since the start and
/// `remaining = ‖d(t)‖` the distance (or angle) still to go (negative values
/// count as zero).
pub fn speed(t: f64, remaining: f64, v0: f64, a0: f64) -> f64 {
    (a0 * t.max(0.0))
        .min(v0)
        .min((2.0 * a0 * remaining.max(0.0)).sqrt())
}

/// Closed-form duration of a rest-to-rest motion of length `distance` under
/// Eq. (4.11), and its peak speed: accelerate at `a0` to `v0`, cruise,
/// decelerate at `a0`. With `d ≥ v₀²/a₀`: `T = d/v₀ + v₀/a₀`, peak `v₀`;
/// shorter motions are triangular, `T = 2√(d/a₀)`, peak `√(a₀d)`.
/// Returns `(duration, peak_speed, triangular)`; the caller checks that
/// `v0, a0 > 0` and `distance ≥ 0`.
pub fn duration(distance: f64, v0: f64, a0: f64) -> (f64, f64, bool) {
    if distance >= v0 * v0 / a0 {
        (distance / v0 + v0 / a0, v0, false)
    } else {
        (2.0 * (distance / a0).sqrt(), (a0 * distance).sqrt(), true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_is_the_law_integrated() {
        // Integrate ẋ = speed(t, d − x) with small steps; compare with the closed form.
        for (d, v0, a0) in [(1.5, 0.01, 0.001), (0.02, 0.01, 0.001), (0.3, 0.05, 0.02)] {
            let (t_closed, peak, tri) = duration(d, v0, a0);
            let (mut x, mut t, mut vmax, dt) = (0.0f64, 0.0f64, 0.0f64, 1e-4);
            while d - x > 1e-9 && t < 10.0 * t_closed {
                let v = speed(t, d - x, v0, a0).max(1e-6);
                vmax = vmax.max(v);
                x += v * dt;
                t += dt;
            }
            assert!(
                (t - t_closed).abs() < 2e-3 * t_closed,
                "{d}: {t} vs {t_closed}"
            );
            assert!(
                (vmax - peak).abs() < 1e-2 * peak,
                "{d}: peak {vmax} vs {peak}"
            );
            assert_eq!(tri, d < v0 * v0 / a0);
        }
        // The cruise case: 1.5 m at 0.01 m/s, 0.001 m/s² → 150 + 10 s.
        assert!((duration(1.5, 0.01, 0.001).0 - 160.0).abs() < 1e-12);
    }

    #[test]
    fn speed_ramps_cruises_and_brakes() {
        let (v0, a0) = (0.01, 0.001);
        assert!((speed(2.0, 5.0, v0, a0) - 0.002).abs() < 1e-15);
        assert!((speed(100.0, 5.0, v0, a0) - 0.01).abs() < 1e-15);
        assert!((speed(100.0, 0.02, v0, a0) - (2.0 * a0 * 0.02f64).sqrt()).abs() < 1e-15);
        assert_eq!(speed(100.0, -1.0, v0, a0), 0.0);
        assert_eq!(speed(-1.0, 1.0, v0, a0), 0.0);
    }
}
