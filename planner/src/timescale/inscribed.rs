//! Inscribed polygon of a 2-variable cone (conservative linearisation).
//!
//! ‖G·z + g‖ ≤ d with G = [ga gb] is the ellipse (z − z0)ᵀQ(z − z0) ≤ r²,
//! Q = GᵀG, z0 = −Q⁻¹Gᵀg, r² = d² − ‖G z0 + g‖². With Q = LLᵀ and
//! w = Lᵀ(z − z0) it is the disc ‖w‖ ≤ r; the regular n-gon with apothem
//! r·cos(π/n) is inscribed in it, and so is its image in z. If G has rank 1
//! the cone is exactly a strip (two half-planes); rank 0 is a constant.
use nalgebra::Vector3;

use super::stage::{HalfPlane, StageCone};

/// Half-planes of the inscribed `sides`-gon of `c`.
pub(crate) fn inscribed_polygon(c: &StageCone, sides: usize, out: &mut Vec<HalfPlane>) {
    let (ga, gb, g, d) = (c.ga, c.gb, c.gc, c.bound);
    let q11 = ga.dot(&ga);
    let q12 = ga.dot(&gb);
    let q22 = gb.dot(&gb);
    let tr = q11 + q22;
    let infeasible = HalfPlane::new(0.0, 0.0, -1.0, c.source, c.item);
    if tr < 1e-24 {
        if g.norm() > d {
            out.push(infeasible);
        }
        return;
    }
    let det = q11 * q22 - q12 * q12;
    if det <= 1e-12 * tr * tr {
        // Rank 1: G z = e·(α u + β x).
        let e: Vector3<f64> = if q11 >= q22 {
            ga / q11.sqrt()
        } else {
            gb / q22.sqrt()
        };
        let (al, be) = (e.dot(&ga), e.dot(&gb));
        let eg = e.dot(&g);
        let disc = eg * eg - g.norm_squared() + d * d;
        if disc < 0.0 {
            out.push(infeasible);
            return;
        }
        let w = disc.sqrt();
        // −eg − w ≤ α u + β x ≤ −eg + w
        out.push(HalfPlane::new(al, be, -eg + w, c.source, c.item));
        out.push(HalfPlane::new(-al, -be, eg + w, c.source, c.item));
        return;
    }
    let (qg1, qg2) = (ga.dot(&g), gb.dot(&g));
    // z0 = −Q⁻¹ (Gᵀg)
    let z0u = -(q22 * qg1 - q12 * qg2) / det;
    let z0x = -(-q12 * qg1 + q11 * qg2) / det;
    let r2 = d * d - (ga * z0u + gb * z0x + g).norm_squared();
    if r2 < 0.0 {
        out.push(infeasible);
        return;
    }
    let r = r2.sqrt();
    // Q = L Lᵀ, L lower triangular.
    let l11 = q11.sqrt();
    let l21 = q12 / l11;
    let l22 = (q22 - l21 * l21).max(0.0).sqrt();
    let apothem = r * (std::f64::consts::PI / sides as f64).cos();
    for j in 0..sides {
        let th = 2.0 * std::f64::consts::PI * j as f64 / sides as f64;
        let (n1, n2) = (th.cos(), th.sin());
        // nᵀ Lᵀ (z − z0) ≤ apothem, Lᵀ = [[l11, l21], [0, l22]]
        let au = l11 * n1;
        let ax = l21 * n1 + l22 * n2;
        out.push(HalfPlane::new(
            au,
            ax,
            apothem + au * z0u + ax * z0x,
            c.source,
            c.item,
        ));
    }
}
