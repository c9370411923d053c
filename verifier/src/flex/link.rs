//! A built flexible link: its bodies, virtual joints, spring laws and load readout.

use rapier3d_f64::dynamics::{
    MultibodyJointHandle, MultibodyJointSet, RigidBodyHandle, RigidBodySet,
};
use rapier3d_f64::math::Pose;
use rapier3d_f64::parry::mass_properties::MassProperties;

use super::error::FlexError;

/// Section axis of a spring DoF: torsion x, bending y, bending z.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionAxis {
    /// Torsion about the tube axis x.
    X,
    /// Bending about y.
    Y,
    /// Bending about z.
    Z,
}

impl SectionAxis {
    /// Index into an `[x, y, z]` moment.
    pub fn index(self) -> usize {
        match self {
            SectionAxis::X => 0,
            SectionAxis::Y => 1,
            SectionAxis::Z => 2,
        }
    }
}

/// The elastic law of one spring DoF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringLaw {
    /// Stiffness k, N·m/rad.
    pub stiffness: f64,
    /// Damping c, N·m·s/rad (written to the multibody's per-DoF damping).
    pub damping: f64,
    /// Saturation moment M_c (Fig. 3.15). The bending DoFs of a station
    /// saturate together: their elastic deflections are scaled so that the
    /// bending moment vector |(k_y δ_y, k_z δ_z)| ≤ M_c; a torsion DoF
    /// saturates on its own, k·clamp(δ, ±M_c/k).
    pub saturation: Option<f64>,
}

impl SpringLaw {
    /// The elastic part of a lone DoF's deflection, δ_e = clamp(δ, ±M_c/k)
    /// (δ itself when linear).
    pub fn elastic_deflection(&self, delta: f64) -> f64 {
        match self.saturation {
            Some(mc) => {
                let dc = mc / self.stiffness;
                delta.clamp(-dc, dc)
            }
            None => delta,
        }
    }
}

/// One spring DoF of a rapier joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDof {
    /// Index of this DoF among the joint's free DoFs.
    pub local_dof: usize,
    /// Index in rapier's 6-D spatial layout (3..6 angular).
    pub spatial: usize,
    /// Section axis the DoF bends/twists about.
    pub axis: SectionAxis,
    /// Spring law.
    pub law: SpringLaw,
}

/// How a rapier joint's coordinates map to a deflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointCoords {
    /// A revolute: the coordinate is the angle.
    Revolute,
    /// A spherical joint: deflection = log(R) (coordinates drift; rest is re-synced).
    Spherical,
}

/// One rapier multibody joint realising (part of) a virtual joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointElement {
    /// The rapier joint (its child body is the link after it).
    pub handle: MultibodyJointHandle,
    /// The child body.
    pub body: RigidBodyHandle,
    /// Coordinate convention.
    pub coords: JointCoords,
    /// Spring DoFs.
    pub dofs: Vec<SpringDof>,
}

/// State of one spring DoF, read from the multibody.
struct DofState {
    element: usize,
    dof: usize,
    /// rapier coordinate.
    q: f64,
    /// Deflection (coordinate, or log(R) component for spherical joints).
    delta: f64,
    /// Joint velocity.
    qd: f64,
    /// Elastic part of the deflection (after saturation).
    elastic: f64,
}

/// A virtual joint: all rapier joints at one station x along the link.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Position along the tube axis from the root, m.
    pub x: f64,
    /// The rapier joints there, proximal first.
    pub elements: Vec<JointElement>,
}

/// Loads at one station, as the wrench the proximal side exerts on the distal
/// side, in the section frame (x along the tube).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationLoad {
    /// Position along the tube axis, m.
    pub x: f64,
    /// Moment [torsion, bending y, bending z], N·m.
    pub moment: [f64; 3],
    /// Elastic deflection [x, y, z] of the springs, rad.
    pub deflection: [f64; 3],
}

impl StationLoad {
    /// Bending moment magnitude √(M_y² + M_z²).
    pub fn bending(&self) -> f64 {
        self.moment[1].hypot(self.moment[2])
    }
}

/// A flexible link attached in a multibody: what the builder made.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexLink {
    /// Link name.
    pub name: String,
    /// Length L, m.
    pub length: f64,
    /// Parent body (the rigid body the root is clamped to).
    pub parent: RigidBodyHandle,
    /// Root stub body, if it has its own.
    pub root_body: Option<RigidBodyHandle>,
    /// Mass properties of the root stub in the parent's frame (added to the
    /// parent by the caller when the stub has no body of its own).
    pub root_stub_mass: MassProperties,
    /// Segment bodies (excluding ghosts and the stub), proximal first.
    pub segments: Vec<RigidBodyHandle>,
    /// Virtual joints, proximal first.
    pub stations: Vec<Station>,
    /// The tip frame (x = L, section orientation) in the last body's frame.
    pub tip_in_body: Pose,
}

impl FlexLink {
    /// The body carrying the tip (attach the next motor joint here).
    pub fn tip_body(&self) -> RigidBodyHandle {
        self.segments.last().copied().unwrap_or(self.parent)
    }

    /// World pose of the tip frame (x = L, section orientation).
    pub fn tip_pose(&self, bodies: &RigidBodySet) -> Option<Pose> {
        bodies
            .get(self.tip_body())
            .map(|b| *b.position() * self.tip_in_body)
    }

    /// Number of generalized DoFs this link adds.
    pub fn ndofs(&self) -> usize {
        self.stations
            .iter()
            .flat_map(|s| s.elements.iter())
            .map(|e| e.dofs.len())
            .sum()
    }

    fn stale(&self, joint: usize) -> FlexError {
        FlexError::StaleJoint {
            link: self.name.clone(),
            joint,
        }
    }

    /// (Re)writes the springs (stiffness, rest) and the per-DoF damping into
    /// the multibody. Call after the whole multibody is assembled, and again
    /// whenever its DoF layout changed (e.g. after the first step of a free root).
    pub fn apply_parameters(&self, mbj: &mut MultibodyJointSet) -> Result<(), FlexError> {
        for (si, st) in self.stations.iter().enumerate() {
            for el in &st.elements {
                let (mb, link_id) = mbj.get_mut(el.handle).ok_or_else(|| self.stale(si))?;
                let assembly = mb
                    .link(link_id)
                    .ok_or_else(|| self.stale(si))?
                    .assembly_id();
                for d in &el.dofs {
                    mb.damping_mut()[assembly + d.local_dof] = d.law.damping;
                    let link = mb.link_mut(link_id).ok_or_else(|| self.stale(si))?;
                    link.joint.set_spring(d.spatial, d.law.stiffness, 0.0);
                }
            }
        }
        self.prepare_step(mbj)
    }

    /// Reads every spring DoF of station `si`: (element, dof, q, δ, q̇) with
    /// δ the deflection (the coordinate for revolutes, log(R) for spherical).
    fn read_station(&self, si: usize, mbj: &MultibodyJointSet) -> Result<Vec<DofState>, FlexError> {
        let mut out = Vec::with_capacity(3);
        for (ei, el) in self.stations[si].elements.iter().enumerate() {
            let (mb, link_id) = mbj.get(el.handle).ok_or_else(|| self.stale(si))?;
            let link = mb.link(link_id).ok_or_else(|| self.stale(si))?;
            let q = link.joint.coords();
            let qd = mb.joint_velocity(link);
            let rot = match el.coords {
                JointCoords::Spherical => Some(link.joint.joint_rot().to_scaled_axis()),
                JointCoords::Revolute => None,
            };
            for (di, d) in el.dofs.iter().enumerate() {
                let delta = match rot {
                    Some(v) => v[d.spatial - 3],
                    None => q[d.spatial],
                };
                out.push(DofState {
                    element: ei,
                    dof: di,
                    q: q[d.spatial],
                    delta,
                    qd: qd[d.local_dof],
                    elastic: delta,
                });
            }
        }
        // Saturation acts on the bending moment vector (a round tube collapses
        // at M_c in any direction): scale the elastic bending deflections so
        // that |(k_y δ_y, k_z δ_z)| ≤ M_c.
        let st = &self.stations[si];
        let law = |s: &DofState| st.elements[s.element].dofs[s.dof];
        let bending = |s: &&mut DofState| law(s).axis != SectionAxis::X;
        let mut m2 = 0.0;
        let mut mc: Option<f64> = None;
        for s in out.iter_mut().filter(bending) {
            let l = law(s).law;
            m2 += (l.stiffness * s.delta).powi(2);
            if let Some(c) = l.saturation {
                mc = Some(mc.map_or(c, |m: f64| m.min(c)));
            }
        }
        if let Some(mc) = mc {
            let m = m2.sqrt();
            if m > mc {
                let scale = mc / m;
                for s in out.iter_mut().filter(bending) {
                    s.elastic = s.delta * scale;
                }
            }
        }
        for s in out.iter_mut().filter(|s| law(s).axis == SectionAxis::X) {
            s.elastic = law(s).law.elastic_deflection(s.delta);
        }
        Ok(out)
    }

    /// Before each physics step: re-synchronises spring rest values so that
    /// k·(q − rest) is the elastic law. Spherical joints: rest = q − log(R)
    /// (removes the coordinate drift of integrated angular velocities).
    /// Saturating springs (PRBM, Fig. 3.15): rest = q − δ_e with the elastic
    /// deflection δ_e scaled so that the bending moment vector stays within
    /// M_c; rapier's implicit spring then applies k·(q⁺ − rest), which
    /// exceeds M_c by at most one step's k·Δq. The law is elastic (unloading
    /// returns along the same curve, no hysteresis).
    pub fn prepare_step(&self, mbj: &mut MultibodyJointSet) -> Result<(), FlexError> {
        for (si, st) in self.stations.iter().enumerate() {
            let needs = st.elements.iter().any(|el| {
                el.coords == JointCoords::Spherical
                    || el.dofs.iter().any(|d| d.law.saturation.is_some())
            });
            if !needs {
                continue;
            }
            let states = self.read_station(si, mbj)?;
            for s in states {
                let el = &st.elements[s.element];
                let d = el.dofs[s.dof];
                let (mb, link_id) = mbj.get_mut(el.handle).ok_or_else(|| self.stale(si))?;
                let link = mb.link_mut(link_id).ok_or_else(|| self.stale(si))?;
                link.joint
                    .set_spring(d.spatial, d.law.stiffness, s.q - s.elastic);
            }
        }
        Ok(())
    }

    /// Loads at every station: M = −(k·δ_e + c·q̇) per DoF (the spring and
    /// damper moments the proximal side applies to the distal side), with δ_e
    /// the elastic deflection of [`Self::prepare_step`].
    pub fn loads(&self, mbj: &MultibodyJointSet) -> Result<Vec<StationLoad>, FlexError> {
        let mut out = Vec::with_capacity(self.stations.len());
        for (si, st) in self.stations.iter().enumerate() {
            let mut load = StationLoad {
                x: st.x,
                moment: [0.0; 3],
                deflection: [0.0; 3],
            };
            for s in self.read_station(si, mbj)? {
                let d = st.elements[s.element].dofs[s.dof];
                let i = d.axis.index();
                load.moment[i] -= d.law.stiffness * s.elastic + d.law.damping * s.qd;
                load.deflection[i] += s.delta;
            }
            out.push(load);
        }
        Ok(out)
    }
}
