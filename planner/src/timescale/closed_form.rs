//! Closed-form systems implementing [`PathDynamics`], for tests and examples:
//! a 1-DOF pendulum and a 2-link planar arm with point masses (Newton–Euler
//! on point masses, which equals the Lagrangian dynamics; gravity along −y,
//! joints about z). Section wrenches follow the sidecar convention: section
//! frame x along the link, y in the plane, z out of the plane; bending about
//! z is component 2 of the `[moment; force]` wrench.
use nalgebra::{DVector, Vector2, Vector3, Vector6};

use super::dynamics::{FrameDerivs, PathDynamics, StageLoads};

fn cross_z(r: Vector2<f64>, f: Vector2<f64>) -> f64 {
    r.x * f.y - r.y * f.x
}

/// Root wrench on a planar system with its joint 1 at the base origin: the moment about
/// z and the in-plane force.
fn root(moment_z: f64, force: Vector2<f64>) -> Vector6<f64> {
    Vector6::new(0.0, 0.0, moment_z, force.x, force.y, 0.0)
}

fn section(theta: f64, moment_z: f64, force: Vector2<f64>) -> Vector6<f64> {
    let ex = Vector2::new(theta.cos(), theta.sin());
    let ey = Vector2::new(-theta.sin(), theta.cos());
    Vector6::new(0.0, 0.0, moment_z, force.dot(&ex), force.dot(&ey), 0.0)
}

/// Point mass `mass` at `length` from a revolute joint about z; q measured
/// from the x axis, gravity `gravity` along −y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    pub mass: f64,
    pub length: f64,
    pub gravity: f64,
}

impl Pendulum {
    /// (τ, section wrench, root wrench) at (q, q̇, q̈): τ = m L² q̈ + m g L cos q.
    pub fn inverse_dynamics(
        &self,
        q: f64,
        v: f64,
        w: f64,
        with_gravity: bool,
    ) -> (f64, Vector6<f64>, Vector6<f64>) {
        let (m, l) = (self.mass, self.length);
        let g = if with_gravity { self.gravity } else { 0.0 };
        let er = Vector2::new(q.cos(), q.sin());
        let et = Vector2::new(-q.sin(), q.cos());
        let acc = et * (l * w) - er * (l * v * v);
        let force = (acc + Vector2::new(0.0, g)) * m;
        let tau = cross_z(er * l, force);
        (tau, section(q, tau, force), root(tau, force))
    }
}

impl PathDynamics for Pendulum {
    fn ndof(&self) -> usize {
        1
    }
    fn loads(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> StageLoads {
        let (tc, wc, rc) = self.inverse_dynamics(q[0], 0.0, 0.0, true);
        let (ta, wa, ra) = self.inverse_dynamics(q[0], 0.0, dq[0], false);
        let (tb, wb, rb) = self.inverse_dynamics(q[0], dq[0], ddq[0], false);
        StageLoads {
            tau: [
                DVector::from_element(1, ta),
                DVector::from_element(1, tb),
                DVector::from_element(1, tc),
            ],
            sections: vec![[wa, wb, wc]],
            root: [ra, rb, rc],
        }
    }
    fn ee(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> FrameDerivs {
        let l = self.length;
        let (q, d1, d2) = (q[0], dq[0], ddq[0]);
        let er = Vector3::new(q.cos(), q.sin(), 0.0);
        let et = Vector3::new(-q.sin(), q.cos(), 0.0);
        FrameDerivs {
            p1: et * (l * d1),
            p2: et * (l * d2) - er * (l * d1 * d1),
            w1: Vector3::new(0.0, 0.0, d1),
            w2: Vector3::new(0.0, 0.0, d2),
        }
    }
}

/// Two-link planar arm: point masses m1, m2 at the ends of links of length
/// l1, l2; q2 relative to link 1; gravity along −y. One section at the root
/// of each link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkArm {
    pub m1: f64,
    pub m2: f64,
    pub l1: f64,
    pub l2: f64,
    pub gravity: f64,
}

/// Joint torques and the force transmitted at each link root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkLoads {
    pub tau: [f64; 2],
    pub root_force: [Vector2<f64>; 2],
    /// Classical acceleration of the tip mass (without gravity).
    pub tip_acc: Vector2<f64>,
}

impl TwoLinkArm {
    /// Newton–Euler on the two point masses at (q, q̇, q̈).
    pub fn inverse_dynamics(
        &self,
        q: [f64; 2],
        v: [f64; 2],
        w: [f64; 2],
        with_gravity: bool,
    ) -> TwoLinkLoads {
        let g = Vector2::new(0.0, if with_gravity { self.gravity } else { 0.0 });
        let (t1, t12) = (q[0], q[0] + q[1]);
        let e1 = Vector2::new(t1.cos(), t1.sin());
        let n1 = Vector2::new(-t1.sin(), t1.cos());
        let e2 = Vector2::new(t12.cos(), t12.sin());
        let n2 = Vector2::new(-t12.sin(), t12.cos());
        let (v12, w12) = (v[0] + v[1], w[0] + w[1]);
        let acc1 = (n1 * w[0] - e1 * (v[0] * v[0])) * self.l1;
        let acc2 = acc1 + (n2 * w12 - e2 * (v12 * v12)) * self.l2;
        let f1 = (acc1 + g) * self.m1;
        let f2 = (acc2 + g) * self.m2;
        let r1 = e1 * self.l1;
        let r2 = r1 + e2 * self.l2;
        let tau2 = cross_z(e2 * self.l2, f2);
        let tau1 = cross_z(r1, f1) + cross_z(r2, f2);
        TwoLinkLoads {
            tau: [tau1, tau2],
            root_force: [f1 + f2, f2],
            tip_acc: acc2,
        }
    }

    /// Tip position.
    pub fn tip(&self, q: [f64; 2]) -> Vector2<f64> {
        let (t1, t12) = (q[0], q[0] + q[1]);
        Vector2::new(
            self.l1 * t1.cos() + self.l2 * t12.cos(),
            self.l1 * t1.sin() + self.l2 * t12.sin(),
        )
    }

    /// Tip velocity J(q)·q̇.
    pub fn tip_velocity(&self, q: [f64; 2], v: [f64; 2]) -> Vector2<f64> {
        let (t1, t12) = (q[0], q[0] + q[1]);
        let n1 = Vector2::new(-t1.sin(), t1.cos());
        let n2 = Vector2::new(-t12.sin(), t12.cos());
        n1 * (self.l1 * v[0]) + n2 * (self.l2 * (v[0] + v[1]))
    }

    fn sections(&self, q: [f64; 2], l: &TwoLinkLoads) -> [Vector6<f64>; 2] {
        [
            section(q[0], l.tau[0], l.root_force[0]),
            section(q[0] + q[1], l.tau[1], l.root_force[1]),
        ]
    }
}

fn arr(v: &DVector<f64>) -> [f64; 2] {
    [v[0], v[1]]
}

impl PathDynamics for TwoLinkArm {
    fn ndof(&self) -> usize {
        2
    }
    fn loads(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> StageLoads {
        let q = arr(q);
        let c = self.inverse_dynamics(q, [0.0; 2], [0.0; 2], true);
        let a = self.inverse_dynamics(q, [0.0; 2], arr(dq), false);
        let b = self.inverse_dynamics(q, arr(dq), arr(ddq), false);
        let (sa, sb, sc) = (
            self.sections(q, &a),
            self.sections(q, &b),
            self.sections(q, &c),
        );
        StageLoads {
            tau: [
                DVector::from_row_slice(&a.tau),
                DVector::from_row_slice(&b.tau),
                DVector::from_row_slice(&c.tau),
            ],
            sections: vec![[sa[0], sb[0], sc[0]], [sa[1], sb[1], sc[1]]],
            root: [
                root(a.tau[0], a.root_force[0]),
                root(b.tau[0], b.root_force[0]),
                root(c.tau[0], c.root_force[0]),
            ],
        }
    }
    fn ee(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> FrameDerivs {
        let (q, d1, d2) = (arr(q), arr(dq), arr(ddq));
        let p1 = self.tip_velocity(q, d1);
        let p2 = self.inverse_dynamics(q, d1, d2, false).tip_acc;
        FrameDerivs {
            p1: Vector3::new(p1.x, p1.y, 0.0),
            p2: Vector3::new(p2.x, p2.y, 0.0),
            w1: Vector3::new(0.0, 0.0, d1[0] + d1[1]),
            w2: Vector3::new(0.0, 0.0, d2[0] + d2[1]),
        }
    }
}
