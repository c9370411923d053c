//! `popup size`: design helpers for one inflatable tube — collapse and wrinkling
//! moments for every formulation, allowed loads, stiffness, first bending
//! frequency, the pressure a tip load needs, payload and gas budget.

use anyhow::{bail, Context, Result};
use clap::Args;
use popup_api::size::{Material, SizeRequest, Subject, MAX_PRESSURE};
use popup_model::beam::Formulation;
use serde_json::{Map, Value};
use std::path::PathBuf;
use std::process::ExitCode;

/// Tube geometry and material, or a robot's inflatable link.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SizeArgs {
    /// Mid-surface radius of the tube, m.
    #[arg(long, required_unless_present = "robot")]
    pub radius: Option<f64>,
    /// Wall (restraint-layer) thickness, m.
    #[arg(long, required_unless_present = "robot")]
    pub thickness: Option<f64>,
    /// Free length of the tube, m.
    #[arg(long, required_unless_present = "robot")]
    pub length: Option<f64>,
    /// Internal (gauge) pressure, Pa. With --robot, defaults to the link's nominal pressure.
    #[arg(long)]
    pub pressure: Option<f64>,
    /// Axial Young's modulus E_x of the wall, Pa [default: 400e6, the PVC of the thesis].
    #[arg(long)]
    pub e_x: Option<f64>,
    /// Hoop Young's modulus E_θ, Pa [default: equal to E_x].
    #[arg(long)]
    pub e_theta: Option<f64>,
    /// Poisson ratio ν_xθ [default: 0.2].
    #[arg(long)]
    pub nu: Option<f64>,
    /// In-plane shear modulus G, Pa [default: E_x / (2 (1 + ν))].
    #[arg(long)]
    pub shear_modulus: Option<f64>,
    /// Wall density, kg/m³ [default: 1400].
    #[arg(long)]
    pub density: Option<f64>,
    /// Read the tube from this robot (URDF; its sidecar .toml beside it).
    #[arg(long, requires = "link", conflicts_with_all = ["radius", "thickness", "length", "e_x", "e_theta", "nu", "shear_modulus", "density"])]
    pub robot: Option<PathBuf>,
    /// The inflatable link of --robot.
    #[arg(long, requires = "robot")]
    pub link: Option<String>,
    /// The EE frame of --robot (the payload's lever arm ends there)
    /// [default: `ee`, else the tip of the robot's chain].
    #[arg(long, requires = "robot")]
    pub ee_frame: Option<String>,
    /// Design formulation for the allowed loads (the thesis uses Wielgosz, Sec. 3.2.1).
    #[arg(long, value_enum, default_value_t = FormulationArg::Wielgosz)]
    pub formulation: FormulationArg,
    /// Safety factor on the wrinkling moment (allowed moment = M_w / SF).
    #[arg(long, default_value_t = 1.0)]
    pub safety_factor: f64,
    /// Tip load, N: prints the pressure needed to carry it without wrinkles.
    #[arg(long)]
    pub tip_load: Option<f64>,
    /// Payload acceleration, m/s²: prints the largest payload mass without wrinkles
    /// (lever arm: the tube length, or with --robot the fully extended chain to the EE).
    #[arg(long)]
    pub accel: Option<f64>,
    /// Tank pressure, Pa: prints the gas per inflation and the inflations per tank.
    #[arg(long)]
    pub tank_pressure: Option<f64>,
    /// Tank volume, m³ (with --tank-pressure).
    #[arg(long, default_value_t = 2e-3)]
    pub tank_volume: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The formulations as a command-line value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FormulationArg {
    Stein,
    Wielgosz,
    Brazier,
    Wood,
    Baruch,
    WoodBaruch,
    Zender,
    Nasa,
    Veldman,
}

impl From<FormulationArg> for Formulation {
    fn from(f: FormulationArg) -> Self {
        match f {
            FormulationArg::Stein => Formulation::Stein,
            FormulationArg::Wielgosz => Formulation::Wielgosz,
            FormulationArg::Brazier => Formulation::Brazier,
            FormulationArg::Wood => Formulation::Wood,
            FormulationArg::Baruch => Formulation::Baruch,
            FormulationArg::WoodBaruch => Formulation::WoodBaruch,
            FormulationArg::Zender => Formulation::Zender,
            FormulationArg::Nasa => Formulation::Nasa,
            FormulationArg::Veldman => Formulation::Veldman,
        }
    }
}

fn finite_positive(name: &str, v: f64) -> Result<f64> {
    if !v.is_finite() || v <= 0.0 {
        bail!("--{name} must be a finite number > 0, got {v:?}");
    }
    Ok(v)
}

fn subject(args: &SizeArgs) -> Result<Subject> {
    if let (Some(robot), Some(link)) = (&args.robot, &args.link) {
        return Ok(Subject::robot_link(
            robot,
            link,
            args.ee_frame.as_deref(),
            args.pressure,
        )?);
    }
    let (Some(r), Some(t), Some(l)) = (args.radius, args.thickness, args.length) else {
        bail!("give --radius, --thickness and --length, or --robot and --link");
    };
    let Some(pressure) = args.pressure else {
        bail!("--pressure (Pa) is required");
    };
    let material = Material {
        e_x: args.e_x,
        e_theta: args.e_theta,
        nu: args.nu,
        shear_modulus: args.shear_modulus,
        density: args.density,
    };
    Subject::tube(r, t, l, material, pressure)
        .context("invalid tube (--radius/--thickness/--length or material flags)")
}

pub fn run(args: &SizeArgs) -> Result<ExitCode> {
    finite_positive("safety-factor", args.safety_factor)?;
    if args.safety_factor < 1.0 {
        bail!("--safety-factor must be ≥ 1, got {}", args.safety_factor);
    }
    let s = subject(args)?;
    if !s.pressure.is_finite() || s.pressure < 0.0 || s.pressure > MAX_PRESSURE {
        bail!(
            "--pressure must be a finite gauge pressure in [0, {MAX_PRESSURE:e}] Pa, got {:?}",
            s.pressure
        );
    }
    let design: Formulation = args.formulation.into();
    for (flag, v) in [
        ("tip-load", args.tip_load),
        ("accel", args.accel),
        ("tank-pressure", args.tank_pressure),
    ] {
        if let Some(v) = v {
            finite_positive(flag, v)?;
        }
    }
    if args.tank_pressure.is_some() {
        finite_positive("tank-volume", args.tank_volume)?;
    }
    let req = SizeRequest {
        formulation: design,
        safety_factor: args.safety_factor,
        tip_load: args.tip_load,
        accel: args.accel,
        tank: args.tank_pressure.map(|p| (p, args.tank_volume)),
    };
    let out = popup_api::size::size(&s, &req)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&Value::Object(out))?);
    } else {
        out!("{}", table(&out, design));
    }
    Ok(ExitCode::SUCCESS)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn table(out: &Map<String, Value>, design: Formulation) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} at p = {:.0} Pa",
        out["subject"].as_str().unwrap_or(""),
        num(&out["pressure"])
    );
    let _ = writeln!(t);
    let _ = writeln!(
        t,
        "  {:<13} {:>9}  {:>12}  {:>12}",
        "formulation", "equation", "M_c [N·m]", "M_w [N·m]"
    );
    for f in Formulation::ALL {
        let row = &out[f.name()];
        let mark = if f == design { "  ← design" } else { "" };
        let _ = writeln!(
            t,
            "  {:<13} {:>9}  {:>12.3}  {:>12.3}{mark}",
            f.name(),
            f.equation(),
            num(&row["collapse_moment"]),
            num(&row["wrinkling_moment"])
        );
    }
    let _ = writeln!(t);
    let _ = writeln!(
        t,
        "  allowed moment M_w/SF (SF = {}) {:>12.3} N·m",
        num(&out["safety_factor"]),
        num(&out["allowed_moment"])
    );
    let _ = writeln!(
        t,
        "  allowed tip force without wrinkles {:>10.3} N",
        num(&out["allowed_tip_force"])
    );
    let _ = writeln!(
        t,
        "  equivalent modulus E_p (Eq. 2.18) {:>11.4e} Pa",
        num(&out["equivalent_young_modulus"])
    );
    let _ = writeln!(
        t,
        "  rotational stiffness 2E_pI/L (2.24) {:>9.4e} N·m/rad",
        num(&out["rotational_stiffness"])
    );
    let _ = writeln!(
        t,
        "  tip stiffness F/v (Eq. 2.22)     {:>12.4e} N/m",
        num(&out["tip_stiffness"])
    );
    let _ = writeln!(
        t,
        "  first bending frequency          {:>12.3} Hz",
        num(&out["first_bending_frequency"])
    );
    if let Some(tl) = out.get("tip_load") {
        match tl["pressure_needed"].as_f64() {
            Some(p) => {
                let _ = writeln!(
                    t,
                    "  pressure for a {:.3} N tip load  {:>12.0} Pa",
                    num(&tl["force"]),
                    p
                );
            }
            None => {
                let _ = writeln!(
                    t,
                    "  pressure for a {:.3} N tip load: none up to 100 MPa",
                    num(&tl["force"])
                );
            }
        }
    }
    if let Some(pl) = out.get("payload") {
        let _ = writeln!(
            t,
            "  max payload at {} m/s² (lever {:.3} m, {}) {:.1} kg",
            num(&pl["acceleration"]),
            num(&pl["lever_arm"]),
            pl["lever_arm_source"].as_str().unwrap_or(""),
            num(&pl["max_mass"])
        );
    }
    if let Some(g) = out.get("gas") {
        let _ = writeln!(
            t,
            "  gas per inflation of {} tube(s)  {:>12.4} kg  ({:.3} dm³ of tank at {:.1} MPa)",
            g["tubes"],
            num(&g["gas_mass_per_inflation"]),
            num(&g["tank_volume_per_inflation"]) * 1e3,
            num(&g["tank_pressure"]) / 1e6
        );
        let _ = writeln!(
            t,
            "  inflations per {:.1} dm³ tank     {:>12}",
            num(&g["tank_volume"]) * 1e3,
            g["inflations_per_tank"]
        );
    }
    t
}
