//! The pneumatic line ODE (`popup_model::pneumatic`) against closed forms of its own
//! assumptions, derived here independently of the code:
//!
//! - choked filling of a rigid volume V from a constant source p₁ (the regulator above its
//!   dropout): q_m = C p₁ ρ₀ √(T₀/T) is constant, so p(t) = K p₁ t, K = C p_ref √(T/T₀)/V,
//!   until p = b p₁ at t_b = b / K;
//! - the ISO 6358 subsonic ellipse after that: with u = (p/p₁ − b)/(1 − b),
//!   du/dt = K √(1 − u²)/(1 − b), so u = sin(K (t − t_b)/(1 − b)) and the fraction f of p₁
//!   is reached at t_f = [b + (1 − b) asin((f − b)/(1 − b))] / K;
//! - steady state p = p_R with the link gas of `beam::gas::inflation_gas_mass`;
//! - mass balance of an isothermal tank: tank mass lost = link mass gained (+ vented);
//! - venting to vacuum is always choked: p(t) = p₀ e^(−K t), time constant 1/K;
//! - an undersized tank equalises with the link at p_T − Δp_dropout = p_link:
//!   p_link = (p_S − Δp) V_t / (V_t + V) in vacuum (isothermal);
//! - the adiabatic tank follows p_T = p_S (m_T/m_T0)^γ.

use std::f64::consts::PI;

use popup_model::beam::gas::{inflation_gas_mass, GasSupply};
use popup_model::beam::{Tube, Wall};
use popup_model::pneumatic::valve::ISO_REFERENCE_PRESSURE;
use popup_model::pneumatic::{
    advance, time_to_fill, time_to_vent, Advance, Line, LineSettings, LineState, PneumaticError,
    Sampler, TankProcess, Until, Valves,
};

/// Prototype link 2 (Sec. 3.2.1): r = 55 mm, L = 600 mm.
fn link2() -> Tube {
    Tube::new(
        0.055,
        0.0005,
        0.6,
        Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
    )
    .unwrap()
}

/// Prototype link 1: r = 85 mm, L = 600 mm.
fn link1() -> Tube {
    Tube::new(
        0.085,
        0.0005,
        0.6,
        Wall::isotropic(400e6, 0.2, 1400.0).unwrap(),
    )
    .unwrap()
}

fn rate_constant(settings: &LineSettings, gas: &GasSupply, volume: f64) -> f64 {
    settings.valve_in.sonic_conductance * ISO_REFERENCE_PRESSURE * (gas.temperature / 293.15).sqrt()
        / volume
}

fn run_to(line: &Line, s: &LineState, valves: &Valves, t: f64) -> LineState {
    match advance(
        line,
        s,
        valves,
        &[Until::Time(t)],
        1e9,
        &mut Sampler::new(f64::INFINITY),
    ) {
        Advance::Reached(s, _) => s,
        other => panic!("did not reach t = {t}: {other:?}"),
    }
}

fn fill_valves(line: &Line, link: usize) -> Valves {
    let mut v = Valves::closed(line.links());
    v.inlet[link] = true;
    v
}

/// Choked phase: p(t) = K p_R t exactly (RK4 integrates a constant rate exactly); T = 250 K
/// checks the √(T/T₀) of ISO 6358.
#[test]
fn choked_filling_is_linear() {
    let gas = GasSupply {
        temperature: 250.0,
        ..GasSupply::default()
    };
    let settings = LineSettings::default();
    let line = Line::new(&gas, &settings, &[link2()]).unwrap();
    let v = PI * 0.055 * 0.055 * 0.6;
    let k = rate_constant(&settings, &gas, v);
    let p1 = settings.regulator.pressure; // vacuum: absolute = gauge
    let t_b = settings.valve_in.critical_pressure_ratio / k;
    let s0 = line.initial_state();
    let valves = fill_valves(&line, 0);
    for frac in [0.25, 0.5, 0.9] {
        let s = run_to(&line, &s0, &valves, frac * t_b);
        let p = line.link_pressure(&s, 0);
        let expected = k * p1 * frac * t_b;
        assert!(
            (p - expected).abs() < 1e-9 * expected,
            "t = {frac} t_b: {p} vs {expected}"
        );
    }
    let s_a = run_to(&line, &s0, &valves, 0.2 * t_b);
    let s_b = run_to(&line, &s0, &valves, 0.8 * t_b);
    let slope = (line.link_pressure(&s_b, 0) - line.link_pressure(&s_a, 0)) / (0.6 * t_b);
    println!("choked slope {slope:.3} Pa/s, t_b = {t_b:.2} s");
    assert!((slope - k * p1).abs() < 1e-9 * k * p1);
}

/// Time to a fraction of p_R through choked and subsonic phases (closed form above), in
/// vacuum, for both prototype links; and the steady state p_R with the gas of the static
/// budget.
#[test]
fn time_to_fraction_and_steady_state() {
    let gas = GasSupply::default();
    let settings = LineSettings::default();
    let line = Line::new(&gas, &settings, &[link1(), link2()]).unwrap();
    let b = settings.valve_in.critical_pressure_ratio;
    for (link, r) in [(0usize, 0.085f64), (1, 0.055)] {
        let k = rate_constant(&settings, &gas, PI * r * r * 0.6);
        for f in [0.2, 0.5, 0.9, 0.99] {
            let expected = if f <= b {
                f / k
            } else {
                (b + (1.0 - b) * ((f - b) / (1.0 - b)).asin()) / k
            };
            let t = time_to_fill(&line, &line.initial_state(), link, f, 1e6).unwrap();
            println!(
                "link {}: t({f}) = {t:.3} s (closed form {expected:.3} s)",
                link + 1
            );
            assert!((t - expected).abs() < 1e-6 * expected, "{t} vs {expected}");
        }
        // the ellipse reaches p_R at t = (b + (1 − b) π/2) / K; well after, p = p_R
        let t_full = (b + (1.0 - b) * PI / 2.0) / k;
        let s = run_to(
            &line,
            &line.initial_state(),
            &fill_valves(&line, link),
            2.0 * t_full,
        );
        let p = line.link_pressure(&s, link);
        assert!((p - 50e3).abs() < 1e-6 * 50e3, "steady state {p}");
        let tube = if link == 0 { link1() } else { link2() };
        let m_static = inflation_gas_mass(&[tube], 50e3, &gas).unwrap();
        assert!((s.link_mass[link] - m_static).abs() < 1e-6 * m_static);
        assert!((line.gas_drawn(&s) - m_static).abs() < 1e-6 * m_static);
    }
}

/// Isothermal tank: the tank loses exactly what the links gain plus what is vented (to
/// 1e-9 relative of the moved gas), in vacuum and in the laboratory (links filled from
/// flat, the bag phase at ambient pressure).
#[test]
fn isothermal_mass_balance() {
    for ambient in [0.0, 101_325.0] {
        let gas = GasSupply {
            ambient_pressure: ambient,
            ..GasSupply::default()
        };
        let line = Line::new(&gas, &LineSettings::default(), &[link1(), link2()]).unwrap();
        let mut s0 = line.initial_state();
        s0.link_mass[1] = line.link_mass_at(1, 50e3);
        let valves = Valves {
            inlet: vec![true, false],
            outlet: vec![false, true],
        };
        let s = run_to(&line, &s0, &valves, 40.0);
        let lost = s0.tank_mass - s.tank_mass;
        let gained = (s.link_mass[0] - s0.link_mass[0]) + (s.link_mass[1] - s0.link_mass[1]);
        let vented = s.vented;
        println!("ambient {ambient}: lost {lost:e} kg, links {gained:e} kg, vented {vented:e} kg");
        assert!(lost > 1e-4 && vented > 1e-4);
        assert!(
            (lost - gained - vented).abs() < 1e-9 * lost,
            "{lost} vs {gained} + {vented}"
        );
        // the tank pressure is p V = m R T of what is left
        let p_t = line.tank_pressure(&s);
        assert!((p_t - s.tank_mass * 287.05 * 293.15 / 2e-3).abs() < 1e-9 * p_t);
    }
}

/// Venting to vacuum through a choked valve: p = p₀ e^(−K t), τ = 1/K = V/(C p_ref) at
/// T = T₀; time to vent to 1 % is τ ln 100.
#[test]
fn vacuum_deflation_is_exponential() {
    let gas = GasSupply::default();
    let settings = LineSettings::default();
    let line = Line::new(&gas, &settings, &[link2()]).unwrap();
    let v = PI * 0.055 * 0.055 * 0.6;
    let tau = v / (settings.valve_out.sonic_conductance * ISO_REFERENCE_PRESSURE);
    let mut s0 = line.initial_state();
    s0.link_mass[0] = line.link_mass_at(0, 50e3);
    let valves = Valves {
        inlet: vec![false],
        outlet: vec![true],
    };
    for n in [0.5, 1.0, 3.0] {
        let s = run_to(&line, &s0, &valves, n * tau);
        let p = line.link_pressure(&s, 0);
        let expected = 50e3 * (-n).exp();
        assert!(
            (p - expected).abs() < 1e-8 * expected,
            "t = {n} tau: {p} vs {expected}"
        );
        assert!((s.vented + s.link_mass[0] - s0.link_mass[0]).abs() < 1e-15);
    }
    let t = time_to_vent(&line, &s0, 0, 0.01, 1e6).unwrap();
    println!("tau = {tau:.2} s, vent to 1 %: {t:.2} s");
    assert!((t - tau * 100f64.ln()).abs() < 1e-6 * t);
}

/// A tank too small for the link: the regulator drops out and tank and link equalise at
/// p_T − Δp = p_link, p_link = (p_S − Δp) V_t / (V_t + V) (vacuum, isothermal), far
/// below p_R; the fill stalls there instead of reaching p_R.
#[test]
fn undersized_tank_equalises_below_p_r() {
    let v = PI * 0.055 * 0.055 * 0.6;
    let gas = GasSupply {
        tank_pressure: 200e3,
        tank_volume: 0.5 * v,
        ..GasSupply::default()
    };
    let settings = LineSettings::default();
    let line = Line::new(&gas, &settings, &[link2()]).unwrap();
    let dp = settings.regulator.dropout;
    let expected = (gas.tank_pressure - dp) * gas.tank_volume / (gas.tank_volume + v);
    let out = advance(
        &line,
        &line.initial_state(),
        &fill_valves(&line, 0),
        &[Until::Rising {
            link: 0,
            pressure: 0.99 * 50e3,
        }],
        1e5,
        &mut Sampler::new(f64::INFINITY),
    );
    let Advance::Stalled(s) = out else {
        panic!("expected a stall, got {out:?}")
    };
    let p = line.link_pressure(&s, 0);
    println!(
        "equalised at {p:.1} Pa (closed form {expected:.1} Pa) after {:.1} s",
        s.time
    );
    assert!((p - expected).abs() < 1e-4 * expected, "{p} vs {expected}");
    assert!((line.tank_pressure(&s) - dp - p).abs() < 1e-3 * expected);
    assert_eq!(line.usable_gas(&s), 0.0);
}

/// Adiabatic tank: after a fill the tank pressure is p_S (m_T/m_T0)^γ of the gas left,
/// below the isothermal tank's for the same gas drawn.
#[test]
fn adiabatic_tank_pressure() {
    let gas = GasSupply {
        tank_volume: 0.1e-3,
        ..GasSupply::default()
    };
    let adiabatic = LineSettings {
        tank_process: TankProcess::Adiabatic,
        ..LineSettings::default()
    };
    let iso = Line::new(&gas, &LineSettings::default(), &[link1()]).unwrap();
    let adi = Line::new(&gas, &adiabatic, &[link1()]).unwrap();
    let s_iso = run_to(&iso, &iso.initial_state(), &fill_valves(&iso, 0), 300.0);
    let s_adi = run_to(&adi, &adi.initial_state(), &fill_valves(&adi, 0), 300.0);
    let m0 = adi.initial_state().tank_mass;
    let expected = 30e6 * (s_adi.tank_mass / m0).powf(1.4);
    assert!((adi.tank_pressure(&s_adi) - expected).abs() < 1e-9 * expected);
    // the regulator holds p_R in both: the same gas is drawn, the pressures differ
    assert!((iso.gas_drawn(&s_iso) - adi.gas_drawn(&s_adi)).abs() < 1e-9 * iso.gas_drawn(&s_iso));
    assert!(adi.tank_pressure(&s_adi) < iso.tank_pressure(&s_iso) - 1e6);
    // and the adiabatic tank has less usable gas left above the dropout
    assert!(adi.usable_gas(&s_adi) < iso.usable_gas(&s_iso));
}

/// A step longer than a tenth of the fastest valve time constant is refused, naming it.
#[test]
fn step_too_long_is_refused() {
    let settings = LineSettings {
        step: 10.0,
        ..LineSettings::default()
    };
    let err = Line::new(&GasSupply::default(), &settings, &[link1(), link2()]).unwrap_err();
    let PneumaticError::StepTooLong {
        link,
        time_constant,
        ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(link, 1);
    assert!((time_constant - PI * 0.055 * 0.055 * 0.6 / (1e-9 * 1e5)).abs() < 1e-9);
    assert!(err.to_string().contains("pneumatic.step"));
    assert!(matches!(
        Line::new(&GasSupply::default(), &LineSettings::default(), &[]),
        Err(PneumaticError::NoLinks)
    ));
}
