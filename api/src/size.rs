//! The design helpers of `popup size` and `popup.size`: a tube's wrinkling
//! and collapse moments under every formulation, its allowed loads,
//! stiffness and first frequency, the pressure a tip load needs, the largest
//! payload for an acceleration, and the gas budget (formulas in
//! [`popup_model::beam`]).

use popup_model::beam::{self, Formulation, Tube, Wall};
use popup_model::kinematics::chain_length;
use popup_model::robot::load_robot;
use serde_json::{json, Map, Value};
use std::path::Path;

use crate::ApiError;

/// The highest pressure sized, Pa (100 MPa: far beyond any inflatable wall,
/// and the top of [`beam::pressure_for_moment`]'s search).
pub const MAX_PRESSURE: f64 = 1e8;

/// What is sized: a tube, its pressure, and the lever arm for payloads.
#[derive(Debug, Clone)]
pub struct Subject {
    pub label: String,
    pub tube: Tube,
    pub pressure: f64,
    pub lever_arm: f64,
    pub lever_source: &'static str,
    /// Every inflatable tube of the robot (for the gas budget), or just this one.
    pub all_tubes: Vec<Tube>,
}

/// The wall material; `None` fields take the thesis' PVC (E 400 MPa, ν 0.2,
/// G = E/(2(1+ν)), 1400 kg/m³, isotropic).
#[derive(Debug, Clone, Copy, Default)]
pub struct Material {
    pub e_x: Option<f64>,
    pub e_theta: Option<f64>,
    pub nu: Option<f64>,
    pub shear_modulus: Option<f64>,
    pub density: Option<f64>,
}

impl Subject {
    /// A free tube of mid-surface radius `r`, wall thickness `t` and length `l`, m.
    pub fn tube(r: f64, t: f64, l: f64, m: Material, pressure: f64) -> Result<Self, ApiError> {
        let e_x = m.e_x.unwrap_or(400e6);
        let nu = m.nu.unwrap_or(0.2);
        let wall = Wall {
            e_x,
            e_theta: m.e_theta.unwrap_or(e_x),
            nu_xtheta: nu,
            shear_modulus: m.shear_modulus.unwrap_or(e_x / (2.0 * (1.0 + nu))),
            density: m.density.unwrap_or(1400.0),
        };
        let tube = Tube::new(r, t, l, wall).map_err(|e| {
            ApiError::argument(
                "radius/thickness/length",
                format!("{r}/{t}/{l}"),
                format!("a valid tube and material ({e})"),
            )
        })?;
        Ok(Subject {
            label: format!("tube r = {r} m, t = {t} m, L = {l} m"),
            all_tubes: vec![tube],
            tube,
            pressure,
            lever_arm: l,
            lever_source: "tube length (load at the tip)",
        })
    }

    /// Inflatable link `link` of the robot at `urdf` (at `pressure`, else its
    /// nominal one), with the lever arm of its chain to the EE frame.
    pub fn robot_link(
        urdf: &Path,
        link: &str,
        ee_frame: Option<&str>,
        pressure: Option<f64>,
    ) -> Result<Self, ApiError> {
        let input = |message: String| ApiError::Input {
            file: urdf.to_path_buf(),
            message,
        };
        let model = load_robot(urdf).map_err(|e| input(format!("cannot load robot: {e}")))?;
        let names: Vec<String> = model
            .inflatables()
            .iter()
            .map(|i| model.bodies()[i.body].name.clone())
            .collect();
        if names.is_empty() {
            return Err(input(format!(
                "--link {link}: the robot has no inflatable links ({}); `popup size --robot` sizes an inflatable link",
                match popup_model::robot::load::has_sidecar(urdf) {
                    Some(s) => format!("its sidecar {} lists no [[inflatable]]", s.display()),
                    None => "it has no sidecar .toml beside the URDF to list them".to_string(),
                }
            )));
        }
        let index = names.iter().position(|n| n == link).ok_or_else(|| {
            input(format!(
                "--link {link} is not an inflatable link; expected one of: {}",
                names.join(", ")
            ))
        })?;
        let infl = &model.inflatables()[index];
        let tube = infl
            .tube()
            .map_err(|e| input(format!("inflatable link {link}: {e}")))?;
        let ee = popup_model::robot::ee_frame_or_default(&model, ee_frame).map_err(|e| {
            input(format!(
                "the payload lever arm needs an EE frame (--ee-frame): {e}"
            ))
        })?;
        let section = infl
            .sections
            .first()
            .copied()
            .ok_or_else(|| input(format!("inflatable link {link} has no section")))?;
        let from = model
            .require_frame(&model.sections()[section].name)
            .map_err(|e| input(format!("section of {link}: {e}")))?;
        let lever_arm = chain_length(&model, from, ee)
            .ok_or_else(|| input(format!("the `ee` frame is not distal of link {link}")))?;
        let all_tubes = model
            .inflatables()
            .iter()
            .map(|i| i.tube())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| input(format!("inflatable links: {e}")))?;
        Ok(Subject {
            label: format!("{} link {}", urdf.display(), link),
            tube,
            pressure: pressure.unwrap_or(infl.params.nominal_pressure),
            lever_arm,
            lever_source: "fully extended chain from the link's root section to the EE",
            all_tubes,
        })
    }
}

/// What to size besides the moments.
#[derive(Debug, Clone, Copy)]
pub struct SizeRequest {
    pub formulation: Formulation,
    pub safety_factor: f64,
    /// Tip load, N: the pressure needed to carry it without wrinkles.
    pub tip_load: Option<f64>,
    /// Payload acceleration, m/s²: the largest payload mass without wrinkles.
    pub accel: Option<f64>,
    /// Tank pressure (Pa) and volume (m³): gas per inflation, inflations per tank.
    pub tank: Option<(f64, f64)>,
}

impl Default for SizeRequest {
    fn default() -> Self {
        SizeRequest {
            formulation: Formulation::Wielgosz,
            safety_factor: 1.0,
            tip_load: None,
            accel: None,
            tank: None,
        }
    }
}

fn finite_positive(key: &'static str, v: f64) -> Result<f64, ApiError> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ApiError::argument(
            key,
            format!("{v:?}"),
            "a finite number > 0",
        ));
    }
    Ok(v)
}

/// Every number of the results finite (`json!` writes a non-finite number
/// as `null`): inputs far out of the models' range overflow. The only `null`
/// allowed is `tip_load.pressure_needed` (no pressure up to 100 MPa).
fn check_finite(key: &str, v: &Value) -> Result<(), ApiError> {
    let bad = || ApiError::NotFinite {
        key: key.to_string(),
    };
    match v {
        Value::Null if key != "tip_load.pressure_needed" => Err(bad()),
        Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => Err(bad()),
        Value::Object(m) => m
            .iter()
            .try_for_each(|(k, v)| check_finite(&format!("{key}.{k}"), v)),
        _ => Ok(()),
    }
}

/// Sizes `s`: one JSON object (the keys of `popup size --json`).
pub fn size(s: &Subject, req: &SizeRequest) -> Result<Map<String, Value>, ApiError> {
    finite_positive("safety_factor", req.safety_factor)?;
    if req.safety_factor < 1.0 {
        return Err(ApiError::argument(
            "safety_factor",
            req.safety_factor,
            "a factor ≥ 1",
        ));
    }
    if !s.pressure.is_finite() || s.pressure < 0.0 || s.pressure > MAX_PRESSURE {
        return Err(ApiError::argument(
            "pressure",
            format!("{:?}", s.pressure),
            format!("a finite gauge pressure in [0, {MAX_PRESSURE:e}] Pa"),
        ));
    }
    let design = req.formulation;
    let sf = req.safety_factor;
    let (tube, p) = (&s.tube, s.pressure);
    let mut out = Map::new();
    out.insert("subject".into(), json!(s.label));
    out.insert("pressure".into(), json!(p));
    out.insert("design_formulation".into(), json!(design.name()));
    out.insert("safety_factor".into(), json!(sf));
    for f in Formulation::ALL {
        out.insert(
            f.name().into(),
            json!({
                "equation": f.equation(),
                "collapse_moment": beam::collapse_moment(f, tube, p),
                "wrinkling_moment": beam::wrinkling_moment(f, tube, p),
            }),
        );
    }
    let m_allow = beam::wrinkling_moment(design, tube, p) / sf;
    out.insert("allowed_moment".into(), json!(m_allow));
    out.insert("allowed_tip_force".into(), json!(m_allow / tube.length));
    out.insert(
        "equivalent_young_modulus".into(),
        json!(beam::moduli::equivalent_young_modulus(tube, p)),
    );
    out.insert(
        "bending_rigidity".into(),
        json!(beam::cantilever::bending_rigidity(tube, p)),
    );
    out.insert(
        "rotational_stiffness".into(),
        json!(beam::cantilever::equivalent_stiffness(tube, p)),
    );
    out.insert(
        "tip_stiffness".into(),
        json!(1.0 / beam::cantilever::tip_deflection(tube, p, 1.0)),
    );
    out.insert(
        "first_bending_frequency".into(),
        json!(beam::dynamics::tube_first_frequency(tube, p, 0.0)),
    );
    let beam_err = |e: beam::BeamError| ApiError::argument("inputs", "", e.to_string());
    if let Some(load) = req.tip_load {
        finite_positive("tip_load", load)?;
        let need = beam::pressure_for_moment(design, tube, load * tube.length, sf);
        out.insert(
            "tip_load".into(),
            json!({ "force": load, "pressure_needed": need }),
        );
    }
    if let Some(a) = req.accel {
        finite_positive("accel", a)?;
        let m = beam::sizing::max_payload_mass(m_allow, a, s.lever_arm).map_err(beam_err)?;
        out.insert(
            "payload".into(),
            json!({ "acceleration": a, "lever_arm": s.lever_arm, "lever_arm_source": s.lever_source, "max_mass": m }),
        );
    }
    if let Some((pt, vt)) = req.tank {
        finite_positive("tank_pressure", pt)?;
        finite_positive("tank_volume", vt)?;
        let supply = beam::gas::GasSupply {
            tank_pressure: pt,
            tank_volume: vt,
            ..Default::default()
        };
        let gas = beam::gas::inflation_gas_mass(&s.all_tubes, p, &supply).map_err(beam_err)?;
        let vol =
            beam::gas::tank_volume_per_inflation(&s.all_tubes, p, &supply).map_err(beam_err)?;
        let n = beam::gas::inflations_per_tank(&s.all_tubes, p, &supply).map_err(beam_err)?;
        out.insert(
            "gas".into(),
            json!({
                "tubes": s.all_tubes.len(),
                "links_volume": beam::gas::links_volume(&s.all_tubes),
                "gas_mass_per_inflation": gas,
                "tank_volume_per_inflation": vol,
                "tank_pressure": pt,
                "tank_volume": vt,
                "inflations_per_tank": n,
            }),
        );
    }
    out.iter().try_for_each(|(k, v)| check_finite(k, v))?;
    Ok(out)
}
