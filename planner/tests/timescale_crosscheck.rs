//! Reachability (RA) and the convex program (SOCP) on the same constraints:
//! same duration within 1e-3 relative (measured: ~1e-6) on every problem
//! both accept, and TOPP-RA behaviour.
use nalgebra::DVector;
use popup_planner::spline::CubicSpline;
use popup_planner::timescale::closed_form::{Pendulum, TwoLinkArm};
use popup_planner::timescale::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_path(seed: u64, ndof: usize, points: usize) -> CubicSpline {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts: Vec<DVector<f64>> = (0..points)
        .map(|_| DVector::from_fn(ndof, |_, _| rng.gen_range(-1.5..1.5)))
        .collect();
    CubicSpline::not_a_knot_uniform(&pts).unwrap()
}

fn both(
    path: &CubicSpline,
    dynamics: Option<&dyn PathDynamics>,
    cons: &[Box<dyn Constraint>],
    n: usize,
    disc: Discretisation,
) -> (TimeScalingOutcome, TimeScalingOutcome) {
    let settings = TimeScalingSettings {
        discretisation: disc,
        ..Default::default()
    };
    let p =
        PreparedProblem::new(path, dynamics, cons, &uniform_grid(0.0, 1.0, n), &settings).unwrap();
    (p.solve_with(Solver::Ra), p.solve_with(Solver::Socp))
}

fn assert_agree(ra: &TimeScalingOutcome, socp: &TimeScalingOutcome, what: &str) -> f64 {
    assert_eq!(ra.status, Status::Optimal, "{what}: ra {:?}", ra.status);
    assert_eq!(
        socp.status,
        Status::Optimal,
        "{what}: socp {:?}",
        socp.status
    );
    let rel = (ra.duration - socp.duration).abs() / ra.duration;
    assert!(
        rel < 1e-3,
        "{what}: ra {} socp {} rel {rel:e}",
        ra.duration,
        socp.duration
    );
    // SOCP is a relaxation-free global optimum of the same discrete problem:
    // it cannot be (meaningfully) slower than RA's profile.
    assert!(socp.duration <= ra.duration * (1.0 + 1e-5), "{what}");
    rel
}

#[test]
fn seven_dof_velocity_and_acceleration_paths_agree() {
    let vmax = vec![2.0, 2.0, 2.5, 2.5, 3.0, 3.0, 3.5];
    let amax = vec![5.0, 5.0, 6.0, 6.0, 8.0, 8.0, 10.0];
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vmax)),
        Box::new(JointAcceleration::new(amax)),
    ];
    for seed in 0..4 {
        let path = random_path(seed, 7, 5);
        for disc in [Discretisation::Interpolation, Discretisation::Collocation] {
            let (ra, socp) = both(&path, None, &cons, 200, disc);
            let rel = assert_agree(&ra, &socp, &format!("seed {seed} {disc:?}"));
            // Interpolation: the greedy pass is optimal (RA = SOCP to solver
            // accuracy). Collocation: a stage's u_max(x) can fall faster than
            // x rises (−2Δ·q″/q′ < −1 near q′ = 0), so the greedy pass is not
            // exactly optimal on coarse grids; measured up to 2.2e-4 here.
            let bound = if disc == Discretisation::Interpolation {
                1e-5
            } else {
                1e-3
            };
            assert!(rel < bound, "seed {seed} {disc:?}: rel {rel:e}");
        }
    }
}

#[test]
fn two_link_torque_limits_agree() {
    let arm = TwoLinkArm {
        m1: 2.0,
        m2: 1.0,
        l1: 0.6,
        l2: 0.5,
        gravity: 9.81,
    };
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![3.0, 3.0])),
        Box::new(JointTorque::rated(vec![30.0, 12.0])),
    ];
    for seed in 10..13 {
        let path = random_path(seed, 2, 4);
        let (ra, socp) = both(&path, Some(&arm), &cons, 150, Discretisation::Interpolation);
        assert_agree(&ra, &socp, &format!("torque seed {seed}"));
    }
}

#[test]
fn two_link_end_effector_speed_and_acceleration_cones_agree() {
    let arm = TwoLinkArm {
        m1: 2.0,
        m2: 1.0,
        l1: 0.6,
        l2: 0.5,
        gravity: 9.81,
    };
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![3.0, 3.0])),
        Box::new(EeSpeed {
            linear: Some(1.0),
            angular: Some(2.5),
        }),
        Box::new(EeAcceleration {
            linear: Some(3.0),
            angular: Some(8.0),
        }),
    ];
    for seed in 20..23 {
        let path = random_path(seed, 2, 4);
        let (ra, socp) = both(&path, Some(&arm), &cons, 150, Discretisation::Interpolation);
        assert_agree(&ra, &socp, &format!("ee seed {seed}"));
    }
}

#[test]
fn wrinkling_cones_agree_and_bind() {
    let arm = TwoLinkArm {
        m1: 1.0,
        m2: 0.5,
        l1: 0.6,
        l2: 0.5,
        gravity: 9.81,
    };
    // static moments are at most ~ (1·0.6 + 0.5·1.1)·9.81 ≈ 11.3 and 2.5 N·m
    let allowed = vec![14.0, 4.0];
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![4.0, 4.0])),
        Box::new(JointAcceleration::new(vec![20.0, 20.0])),
        Box::new(Wrinkling::new(allowed.clone())),
    ];
    let free: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![4.0, 4.0])),
        Box::new(JointAcceleration::new(vec![20.0, 20.0])),
    ];
    for seed in 30..33 {
        let path = random_path(seed, 2, 4);
        let (ra, socp) = both(&path, Some(&arm), &cons, 150, Discretisation::Interpolation);
        assert_agree(&ra, &socp, &format!("wrinkling seed {seed}"));
        let (ra_free, _) = both(&path, Some(&arm), &free, 150, Discretisation::Interpolation);
        assert!(
            ra.duration > ra_free.duration * 1.01,
            "seed {seed}: wrinkling should bind"
        );
    }
}

#[test]
fn inscribed_polygon_is_conservative_and_close() {
    let pend = Pendulum {
        mass: 1.0,
        length: 0.8,
        gravity: 9.81,
    };
    let p = |v: f64| DVector::from_element(1, v);
    let path = CubicSpline::not_a_knot_uniform(&[p(-1.0), p(0.3), p(1.2)]).unwrap();
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![5.0])),
        Box::new(Wrinkling::new(vec![10.0])),
        Box::new(EeAcceleration {
            linear: Some(6.0),
            angular: None,
        }),
    ];
    let grid = uniform_grid(0.0, 1.0, 120);
    let exact = time_scale(
        &path,
        Some(&pend),
        &cons,
        &grid,
        &TimeScalingSettings::default(),
    )
    .unwrap();
    let socp = time_scale(
        &path,
        Some(&pend),
        &cons,
        &grid,
        &TimeScalingSettings {
            solver: Solver::Socp,
            ..Default::default()
        },
    )
    .unwrap();
    assert_agree(&exact, &socp, "pendulum cones");
    for sides in [8, 32, 128] {
        let s = TimeScalingSettings {
            cones: ConeHandling::InscribedPolygon,
            polygon_sides: sides,
            ..Default::default()
        };
        let poly = time_scale(&path, Some(&pend), &cons, &grid, &s).unwrap();
        assert_eq!(poly.status, Status::Optimal);
        assert!(
            poly.duration >= exact.duration * (1.0 - 1e-9),
            "{sides}: polygon must be conservative"
        );
        // apothem ratio cos(π/n) bounds the loss
        let loss = poly.duration / exact.duration - 1.0;
        let bound = 1.0 / (std::f64::consts::PI / sides as f64).cos() - 1.0;
        assert!(loss <= bound + 1e-9, "{sides}: loss {loss:e} > {bound:e}");
    }
}

#[test]
fn reachability_profile_is_the_pointwise_maximal_one() {
    // Known TOPP-RA property: the greedy forward pass inside the controllable
    // sets yields (up to the flat, zig-zagging arcs where a velocity limit
    // binds) the largest feasible ṡ at every grid point, so the convex optimum
    // follows it point by point.
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![1.0; 3])),
        Box::new(JointAcceleration::new(vec![2.0; 3])),
    ];
    let path = random_path(7, 3, 6);
    let (ra, socp) = both(&path, None, &cons, 300, Discretisation::Interpolation);
    assert_agree(&ra, &socp, "pointwise");
    let top = ra.sd.iter().cloned().fold(0.0, f64::max);
    for (k, (a, b)) in ra.sd.iter().zip(&socp.sd).enumerate() {
        assert!((a - b).abs() < 1e-3 * top, "k {k}: ra {a} socp {b}");
    }
    // and the grid duration converges: N = 300 vs N = 1200 within 0.2 %
    let (fine, _) = both(&path, None, &cons, 1200, Discretisation::Interpolation);
    assert!((fine.duration - ra.duration).abs() < 2e-3 * fine.duration);
}

#[test]
fn pseudo_jerk_slows_the_convex_solution_and_reachability_warns() {
    let path = random_path(3, 2, 4);
    let mut cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![2.0, 2.0])),
        Box::new(JointAcceleration::new(vec![4.0, 4.0])),
    ];
    let (ra, socp) = both(&path, None, &cons, 100, Discretisation::Interpolation);
    assert_agree(&ra, &socp, "no jerk");
    cons.push(Box::new(PseudoJerk { j: 5.0 }));
    let (ra_j, socp_j) = both(&path, None, &cons, 100, Discretisation::Interpolation);
    assert_eq!(socp_j.status, Status::Optimal);
    assert!(socp_j.duration > socp.duration * 1.001);
    let grid = &socp_j.grid;
    for k in 0..socp_j.sdd.len() - 1 {
        let ds = 0.5 * (grid[k + 2] - grid[k]);
        assert!(
            (socp_j.sdd[k + 1] - socp_j.sdd[k]).abs() <= 5.0 * ds * (1.0 + 1e-5) + 1e-7,
            "k {k}"
        );
    }
    assert!(ra_j.warnings.iter().any(|w| w.contains("pseudo-jerk")));
    assert!((ra_j.duration - ra.duration).abs() < 1e-12);
}

#[test]
fn linear_max_speed_objective_gives_the_same_duration() {
    let arm = TwoLinkArm {
        m1: 2.0,
        m2: 1.0,
        l1: 0.6,
        l2: 0.5,
        gravity: 9.81,
    };
    let cons: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![3.0, 3.0])),
        Box::new(JointTorque::rated(vec![30.0, 12.0])),
        Box::new(Wrinkling::new(vec![25.0, 8.0])),
    ];
    for seed in 40..43 {
        let path = random_path(seed, 2, 4);
        let grid = uniform_grid(0.0, 1.0, 150);
        let exact = TimeScalingSettings {
            solver: Solver::Socp,
            ..Default::default()
        };
        let linear = TimeScalingSettings {
            socp_objective: SocpObjective::MaxSpeed,
            ..exact.clone()
        };
        let a = time_scale(&path, Some(&arm), &cons, &grid, &exact).unwrap();
        let b = time_scale(&path, Some(&arm), &cons, &grid, &linear).unwrap();
        let ra = time_scale(
            &path,
            Some(&arm),
            &cons,
            &grid,
            &TimeScalingSettings::default(),
        )
        .unwrap();
        assert_agree(&ra, &a, "exact objective");
        assert_agree(&ra, &b, "max-speed objective");
        assert!(
            (a.duration - b.duration).abs() < 1e-5 * a.duration,
            "seed {seed}: {} vs {}",
            a.duration,
            b.duration
        );
    }
}
