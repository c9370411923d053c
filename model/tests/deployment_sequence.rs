//! Deployment and withdrawal sequences (`popup_model::deployment`) on the prototype's two
//! links (Sec. 3.2.1: link 1 r = 85 mm, link 2 r = 55 mm, L = 600 mm; p_R = 50 kPa; tank
//! 2 dm³ at p_S = 30 MPa, Sec. 3.2.2), against closed forms derived here:
//!
//! - fill from flat in vacuum through a choked-then-subsonic ISO 6358 valve: fraction f of
//!   p_R at t_f = [b + (1 − b) asin((f − b)/(1 − b))] / K, K = C p_ref / V (T = T₀);
//! - vent to vacuum: p = p₀ e^(−K t);
//! - gas of a link at gauge p: (p + p_amb) V / (R T), isothermal tank p_T = m R T / V_t;
//! - an undersized tank equalises with the link at p_T − Δp = p_link;
//! - Wielgosz M_w = M_c / 2 = (π²/8) p r³ (Eq. 2.5).

use std::f64::consts::PI;

use popup_model::beam::collapse::CollapseSettings;
use popup_model::beam::gas::GasSupply;
use popup_model::beam::{Formulation, Tube, Wall};
use popup_model::deployment::{
    deploy, mission_budget, motion_bounds, ramp_wrinkling_moment, window_wrinkling_moment,
    withdraw, wrinkling_history, BudgetStatus, DeploymentError, Event, MissionSettings, MotionKind,
    Port, SequenceKind, SequenceSettings, Stage, ValveCommand,
};
use popup_model::pneumatic::{Line, LineSettings};

const R_GAS: f64 = 287.05;
const T: f64 = 293.15;
const B: f64 = 0.3;

fn tube(r: f64) -> Tube {
    Tube::new(r, 0.0005, 0.6, Wall::isotropic(400e6, 0.2, 1400.0).unwrap()).unwrap()
}

fn links() -> Vec<Tube> {
    vec![tube(0.085), tube(0.055)]
}

fn volume(r: f64) -> f64 {
    PI * r * r * 0.6
}

/// K = C p_ref / V of the default 0.1 dm³/(s·bar) valve at T = T₀.
fn k(r: f64) -> f64 {
    1e-9 * 100e3 / volume(r)
}

fn t_fill(r: f64, f: f64) -> f64 {
    (B + (1.0 - B) * ((f - B) / (1.0 - B)).asin()) / k(r)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn valve_time(events: &[Event], link: usize, port: Port, command: ValveCommand) -> f64 {
    events
        .iter()
        .find_map(|e| match *e {
            Event::Valve {
                time,
                link: l,
                port: p,
                command: c,
            } if l == link && p == port && c == command => Some(time),
            _ => None,
        })
        .expect("valve event")
}

fn motion(events: &[Event], link: usize) -> (f64, f64, MotionKind) {
    events
        .iter()
        .find_map(|e| match *e {
            Event::Motion {
                start,
                end,
                link: l,
                kind,
            } if l == link => Some((start, end, kind)),
            _ => None,
        })
        .expect("motion event")
}

/// Fig. 2.3 deployment in vacuum: V2in, unroll link 2 at 0.5 p_R, V2in closes at 0.99 p_R,
/// then V1in and link 1; event times and gas per step from the closed forms.
#[test]
fn prototype_deployment_timeline() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let rules = SequenceSettings::default();
    let tl = deploy(&line, &line.initial_state(), &rules).unwrap();
    assert_eq!(tl.kind, SequenceKind::Deployment);
    assert_eq!(
        tl.phases.iter().map(|p| p.link).collect::<Vec<_>>(),
        vec![1, 0]
    );
    // link 2 (index 1) first
    let close2 = valve_time(&tl.events, 1, Port::In, ValveCommand::Close);
    assert_eq!(valve_time(&tl.events, 1, Port::In, ValveCommand::Open), 0.0);
    assert!(rel(close2, t_fill(0.055, 0.99)) < 1e-6, "{close2}");
    let (m_start, m_end, kind) = motion(&tl.events, 1);
    assert_eq!(kind, MotionKind::Unroll);
    assert!(rel(m_start, t_fill(0.055, 0.5)) < 1e-6);
    assert!((m_end - m_start - 10.0).abs() < 1e-9);
    // link 1 starts when V2in has closed (the unroll ended before)
    let open1 = valve_time(&tl.events, 0, Port::In, ValveCommand::Open);
    assert_eq!(open1, close2);
    let close1 = valve_time(&tl.events, 0, Port::In, ValveCommand::Close);
    assert!(rel(close1 - open1, t_fill(0.085, 0.99)) < 1e-6);
    println!(
        "deploy: V2in closes {close2:.2} s, V1in closes {close1:.2} s, gas {:.4e} kg",
        tl.gas_drawn
    );
    // events are in time order
    assert!(tl.events.windows(2).all(|w| w[0].time() <= w[1].time()));
    // gas per step = (0.99 p_R) V / (R T) from flat; tank pressure from what is left
    for (phase, r) in tl.phases.iter().zip([0.055, 0.085]) {
        let m = 0.99 * 50e3 * volume(r) / (R_GAS * T);
        assert!(rel(phase.gas_drawn, m) < 1e-9, "{} vs {m}", phase.gas_drawn);
        assert!(rel(phase.pressure_end, 0.99 * 50e3) < 1e-9);
        assert_eq!(phase.gas_vented, 0.0);
    }
    let total = 0.99 * 50e3 * (volume(0.055) + volume(0.085)) / (R_GAS * T);
    assert!(rel(tl.gas_drawn, total) < 1e-9);
    let p_tank = (30e6 * 2e-3 / (R_GAS * T) - total) * R_GAS * T / 2e-3;
    assert!(rel(line.tank_pressure(&tl.end), p_tank) < 1e-12);
    // samples: every link's p(t) is there, and the last one is the end
    let last = tl.samples.last().unwrap();
    assert_eq!(last.time, tl.end.time);
    assert!(rel(last.link_pressure[0], 0.99 * 50e3) < 1e-9);
}

/// A long unroll holds the next link back: V1in opens when link 2's unroll ends.
#[test]
fn next_link_waits_for_the_motion() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let rules = SequenceSettings {
        motion_duration: 200.0,
        motion_start_fraction: 0.0,
        ..SequenceSettings::default()
    };
    let tl = deploy(&line, &line.initial_state(), &rules).unwrap();
    let (m_start, m_end, _) = motion(&tl.events, 1);
    assert_eq!(m_start, 0.0);
    assert_eq!(
        valve_time(&tl.events, 0, Port::In, ValveCommand::Open),
        m_end
    );
    assert_eq!(tl.phases[0].end(), 200.0);
}

/// Withdrawal after the deployment: V2out, roll at 0.1 p_R, V2out closes at 0.01 p_R
/// (τ ln(p₀/p)), then link 1; everything drawn is vented.
#[test]
fn prototype_withdrawal_timeline() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let rules = SequenceSettings::default();
    let deployed = deploy(&line, &line.initial_state(), &rules).unwrap();
    let tl = withdraw(&line, &deployed.end, &rules).unwrap();
    let t0 = deployed.end.time;
    assert_eq!(valve_time(&tl.events, 1, Port::Out, ValveCommand::Open), t0);
    let (roll_start, roll_end, kind) = motion(&tl.events, 1);
    assert_eq!(kind, MotionKind::Roll);
    assert!(rel(roll_start - t0, (0.99f64 / 0.1).ln() / k(0.055)) < 1e-6);
    let close2 = valve_time(&tl.events, 1, Port::Out, ValveCommand::Close);
    let vent2 = (0.99f64 / 0.01).ln() / k(0.055);
    assert!(roll_end < t0 + vent2);
    assert!(rel(close2 - t0, vent2) < 1e-6, "{close2}");
    let open1 = valve_time(&tl.events, 0, Port::Out, ValveCommand::Open);
    assert_eq!(open1, close2);
    let close1 = valve_time(&tl.events, 0, Port::Out, ValveCommand::Close);
    assert!(rel(close1 - open1, (0.99f64 / 0.01).ln() / k(0.085)) < 1e-6);
    assert_eq!(tl.gas_drawn, 0.0);
    assert!(rel(tl.gas_vented, deployed.gas_drawn) < 1e-9);
    assert!(tl.end.link_mass.iter().all(|&m| m == 0.0));
    println!(
        "withdraw: {:.1} s, vented {:.4e} kg",
        tl.duration(),
        tl.gas_vented
    );
}

/// A 500 kPa tank fills link 2 but not link 1: the error names link 1 (index 0, V1in),
/// the pressure it equalised at, (p_T − Δp) V_t / (V_t + V₁), and gas needed > available.
#[test]
fn tank_short_names_the_link() {
    let gas = GasSupply {
        tank_pressure: 500e3,
        ..GasSupply::default()
    };
    let line = Line::new(&gas, &LineSettings::default(), &links()).unwrap();
    let err = deploy(&line, &line.initial_state(), &SequenceSettings::default()).unwrap_err();
    let DeploymentError::TankShort {
        link,
        pressure_reached,
        pressure_needed,
        gas_needed,
        gas_available,
        ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(link, 0);
    let p_t1 = 500e3 - 0.99 * 50e3 * volume(0.055) / 2e-3;
    let expected = (p_t1 - 100e3) * 2e-3 / (2e-3 + volume(0.085));
    println!("link 1 equalised at {pressure_reached:.1} Pa (closed form {expected:.1})");
    assert!(rel(pressure_reached, expected) < 1e-4);
    assert!(rel(pressure_needed, 0.99 * 50e3) < 1e-12);
    assert!(gas_needed > gas_available);
    assert!(rel(gas_needed, 0.99 * 50e3 * volume(0.085) / (R_GAS * T)) < 1e-12);
    assert!(rel(gas_available, (p_t1 - 150e3) * 2e-3 / (R_GAS * T)) < 1e-9);
    let msg = err.to_string();
    assert!(msg.contains("V1in") && msg.contains("needed"), "{msg}");
}

/// Sec. 3.2.2: the 2 dm³ tank at 30 MPa inflates both prototype links at 50 kPa "more than
/// 10 times". With the regulator's 100 kPa dropout and valves closing at 0.99 p_R, the full
/// cycles are ⌊(p_S − p_R − p_amb − Δp) V_t / ((0.99 p_R + p_amb) ΣV)⌋: 20 in the
/// laboratory, 62 in vacuum; the next deployment runs short, and every complete cycle
/// vents what it drew.
#[test]
fn prototype_tank_gives_more_than_ten_deployments() {
    let v = volume(0.085) + volume(0.055);
    for (ambient, expected_cycles) in [(101_325.0, 20usize), (0.0, 62)] {
        let gas = GasSupply {
            ambient_pressure: ambient,
            ..GasSupply::default()
        };
        let closed = ((30e6 - 50e3 - ambient - 100e3) * 2e-3 / ((0.99 * 50e3 + ambient) * v))
            .floor() as usize;
        assert_eq!(closed, expected_cycles);
        let line = Line::new(&gas, &LineSettings::default(), &links()).unwrap();
        let mission = MissionSettings {
            deployments: 100,
            work_duration: 0.0,
            ..MissionSettings::default()
        };
        let budget = mission_budget(
            &line,
            &line.initial_state(),
            &SequenceSettings {
                sample_interval: 1e4,
                ..SequenceSettings::default()
            },
            &mission,
        )
        .unwrap();
        let BudgetStatus::Short {
            cycle,
            stage,
            gas_needed,
            gas_available,
            ..
        } = budget.status
        else {
            panic!("{:?}", budget.status)
        };
        println!(
            "ambient {ambient} Pa: {cycle} full deployments, then short ({gas_needed:.3e} kg \
             needed, {gas_available:.3e} kg usable)"
        );
        assert!(cycle > 10);
        assert_eq!(cycle, expected_cycles);
        assert_eq!(budget.cycles.len(), cycle);
        assert_eq!(stage, Stage::Deployment);
        let drawn_full: f64 = budget.cycles.iter().map(|c| c.deployment_gas).sum();
        assert!(rel(budget.gas_vented, drawn_full) < 1e-9);
        // all usable gas was drawn in the end (the last, failed inflation took the rest)
        assert!(budget.gas_drawn >= budget.usable_gas_start);
    }
}

/// Leaks: 5 Pa/s for an hour drops 18 kPa; each top-up restores 0.99 p_R from 0.9 p_R
/// (4.5 kPa), so 4 top-ups per link, drawing 4 · 4.5 kPa · V / (R T), and the link leaks
/// 18 kPa · V / (R T). Mass balance: drawn = vented + leaked. A tank that covers the
/// deployment but not the top-ups is short at the top-up stage.
#[test]
fn leaks_and_top_ups() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let rules = SequenceSettings::default();
    let mission = MissionSettings {
        deployments: 2,
        work_duration: 3600.0,
        leak_rate: 5.0,
        top_up_fraction: 0.9,
    };
    let budget = mission_budget(&line, &line.initial_state(), &rules, &mission).unwrap();
    assert!(matches!(budget.status, BudgetStatus::Sufficient { .. }));
    assert_eq!(budget.cycles.len(), 2);
    let v = volume(0.085) + volume(0.055);
    for c in &budget.cycles {
        assert_eq!(c.top_ups, vec![4, 4]);
        assert!(rel(c.top_up_gas, 4.0 * 4500.0 * v / (R_GAS * T)) < 1e-9);
        assert!(rel(c.leaked_gas, 18e3 * v / (R_GAS * T)) < 1e-12);
        // the withdrawal vents what is left: 0.99 p_R − 18 kPa + 4 · 4.5 kPa = 0.99 p_R
        assert!(rel(c.withdrawal_vented, 0.99 * 50e3 * v / (R_GAS * T)) < 1e-9);
    }
    assert!(rel(budget.gas_drawn, budget.gas_vented + budget.gas_leaked) < 1e-9);
    // a tank with room for the deployment only
    let deploy_gas = 0.99 * 50e3 * v / (R_GAS * T);
    let p_s = 150e3 + 1.2 * deploy_gas * R_GAS * T / 2e-3;
    let small = Line::new(
        &GasSupply {
            tank_pressure: p_s,
            ..GasSupply::default()
        },
        &LineSettings::default(),
        &links(),
    )
    .unwrap();
    let budget = mission_budget(&small, &small.initial_state(), &rules, &mission).unwrap();
    let BudgetStatus::Short {
        cycle,
        stage,
        gas_needed,
        gas_available,
        ..
    } = budget.status
    else {
        panic!("{:?}", budget.status)
    };
    assert_eq!((cycle, stage), (0, Stage::TopUp));
    assert!(gas_needed > gas_available);
}

/// M_w(p(t)) over the deployment with Wielgosz (π²/8) p r³: the unroll of each link is
/// bounded by M_w at its start (0.5 p_R), and at the end link 1 (r = 85 mm) has
/// M_w(0.99 · 50 kPa) = 0.99 · 37.9 N·m (Sec. 4.3.2 quotes M_w ≈ 39 N·m at 50 kPa).
#[test]
fn wrinkling_moment_during_the_ramp() {
    let tubes = links();
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &tubes).unwrap();
    let rules = SequenceSettings::default();
    let tl = deploy(&line, &line.initial_state(), &rules).unwrap();
    let wielgosz = CollapseSettings::default();
    assert_eq!(wielgosz.formulation, Formulation::Wielgosz);
    let mw = |p: f64, r: f64| PI * PI / 8.0 * p * r * r * r;
    let bounds = motion_bounds(&tl, &tubes, &wielgosz);
    assert_eq!(bounds.len(), 2);
    for b in &bounds {
        let r = [0.085, 0.055][b.link];
        assert_eq!(b.kind, MotionKind::Unroll);
        assert!(rel(b.pressure, 25e3) < 1e-9, "{}", b.pressure);
        assert!(rel(b.wrinkling_moment, mw(25e3, r)) < 1e-9);
    }
    let history = wrinkling_history(&tl, &tubes, &wielgosz);
    let end = history.last().unwrap();
    assert!(rel(end[0], mw(0.99 * 50e3, 0.085)) < 1e-9);
    assert!((mw(50e3, 0.085) - 38.5).abs() < 1.0);
    // M_w(p(t)) never decreases during the deployment
    for link in 0..2 {
        assert!(history.windows(2).all(|w| w[1][link] >= w[0][link] - 1e-12));
    }
}

/// The window bound is conservative however coarse the sampling: with samples 30 s apart,
/// the least M_w over a window inside link 2's fill is at most M_w of the closed-form
/// p(t₀) (inflation: the start), and inside its vent at most M_w of p(t₁) (deflation:
/// the end); both for Wielgosz and for Veldman (shell term: M_w > 0 at p = 0).
#[test]
fn window_bound_is_conservative() {
    let tubes = links();
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &tubes).unwrap();
    let coarse = SequenceSettings {
        sample_interval: 30.0,
        ..SequenceSettings::default()
    };
    let tl = deploy(&line, &line.initial_state(), &coarse).unwrap();
    let wd = withdraw(&line, &tl.end, &coarse).unwrap();
    let b = B;
    let p_fill = |t: f64| {
        let k2 = k(0.055);
        if t <= b / k2 {
            k2 * 50e3 * t
        } else {
            50e3 * (b + (1.0 - b) * (k2 * (t - b / k2) / (1.0 - b)).sin())
        }
    };
    let t_w = wd.start.time;
    let p_vent = |t: f64| 0.99 * 50e3 * (-k(0.055) * (t - t_w)).exp();
    for formulation in [Formulation::Wielgosz, Formulation::Veldman] {
        let c = CollapseSettings {
            formulation,
            ..CollapseSettings::default()
        };
        for (t0, t1) in [(5.0, 17.0), (12.0, 44.0), (31.0, 61.0)] {
            let bound = window_wrinkling_moment(&tl, &tubes[1], &c, 1, t0, t1);
            let exact = ramp_wrinkling_moment(&c, &tubes[1], p_fill(t0), p_fill(t1));
            assert!(
                bound <= exact * (1.0 + 1e-12),
                "{formulation:?} [{t0}, {t1}]: {bound} > {exact}"
            );
            assert!(exact == c.wrinkling_moment(&tubes[1], p_fill(t0)));
        }
        for (d0, d1) in [(7.0, 19.0), (40.0, 100.0)] {
            let (t0, t1) = (t_w + d0, t_w + d1);
            let bound = window_wrinkling_moment(&wd, &tubes[1], &c, 1, t0, t1);
            let exact = ramp_wrinkling_moment(&c, &tubes[1], p_vent(t0), p_vent(t1));
            assert!(
                bound <= exact * (1.0 + 1e-12),
                "{formulation:?} vent: {bound} > {exact}"
            );
            assert!(exact == c.wrinkling_moment(&tubes[1], p_vent(t1)));
        }
    }
    // with fine samples the bound approaches the exact value
    let fine = deploy(
        &line,
        &line.initial_state(),
        &SequenceSettings {
            sample_interval: 0.0,
            ..SequenceSettings::default()
        },
    )
    .unwrap();
    let c = CollapseSettings::default();
    let bound = window_wrinkling_moment(&fine, &tubes[1], &c, 1, 12.0, 44.0);
    let exact = c.wrinkling_moment(&tubes[1], p_fill(12.0));
    assert!(
        // (up to the ODE's agreement with the closed form, ~1e-14)
        bound <= exact * (1.0 + 1e-9) && rel(bound, exact) < 0.01,
        "{bound} vs {exact}"
    );
}

/// Deterministic: the same inputs give the same timeline, bit for bit.
#[test]
fn deterministic() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let a = deploy(&line, &line.initial_state(), &SequenceSettings::default()).unwrap();
    let b = deploy(&line, &line.initial_state(), &SequenceSettings::default()).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
}

/// Adiabatic tank (p_T = p_S (m/m₀)^γ): the regulator drops out with more gas left, so
/// the laboratory prototype gets ⌊p_S V_t (1 − (p_min/p_S)^(1/γ)) / ((0.99 p_R + p_amb) ΣV)⌋
/// = 19 deployments instead of the isothermal 20.
#[test]
fn adiabatic_tank_gives_fewer_deployments() {
    let ambient = 101_325.0;
    let gas = GasSupply {
        ambient_pressure: ambient,
        ..GasSupply::default()
    };
    let settings = LineSettings {
        tank_process: popup_model::pneumatic::TankProcess::Adiabatic,
        ..LineSettings::default()
    };
    let v = volume(0.085) + volume(0.055);
    let p_min = 50e3 + ambient + 100e3;
    let closed = (30e6 * 2e-3 * (1.0 - (p_min / 30e6f64).powf(1.0 / 1.4))
        / ((0.99 * 50e3 + ambient) * v))
        .floor() as usize;
    assert_eq!(closed, 19);
    let line = Line::new(&gas, &settings, &links()).unwrap();
    let mission = MissionSettings {
        deployments: 100,
        work_duration: 0.0,
        ..MissionSettings::default()
    };
    let rules = SequenceSettings {
        sample_interval: 1e4,
        ..SequenceSettings::default()
    };
    let budget = mission_budget(&line, &line.initial_state(), &rules, &mission).unwrap();
    let BudgetStatus::Short { cycle, .. } = budget.status else {
        panic!("{:?}", budget.status)
    };
    assert_eq!(cycle, closed);
}

/// Sec. 1.2.1: two Canadarm1-sized links (L = 6 m, r = 165 mm) at 100 kPa from a 30 MPa
/// tank need "4 dm³" of tank per inflation cycle. Through the line (valves of
/// 1 dm³/(s·bar), vacuum) the gas drawn, as tank volume drained from p_S to
/// p_R + Δp, is 3.4 dm³ (the static budget's figure, less 1 % for the valve closing at
/// 0.99 p_R): within ±25 % of the thesis' rounded 4 dm³. With the default 0.1 dm³/(s·bar)
/// valves the 0.51 m³ links take longer than `max_phase_duration`, which is an error
/// naming the link.
#[test]
fn canadarm_deployment_gas() {
    let arm = Tube::new(
        0.165,
        0.002,
        6.0,
        Wall::isotropic(75e9, 0.3, 1400.0).unwrap(),
    )
    .unwrap();
    let tubes = vec![arm, arm];
    let gas = GasSupply {
        tank_volume: 0.1,
        ..GasSupply::default()
    };
    let mut settings = LineSettings::default();
    settings.regulator.pressure = 100e3;
    let slow = Line::new(&gas, &settings, &tubes).unwrap();
    let err = deploy(&slow, &slow.initial_state(), &SequenceSettings::default()).unwrap_err();
    assert!(
        matches!(
            err,
            DeploymentError::PhaseTimeout {
                link: 1,
                kind: SequenceKind::Deployment,
                ..
            }
        ),
        "{err:?}"
    );
    settings.valve_in.sonic_conductance = 1e-8;
    settings.valve_out.sonic_conductance = 1e-8;
    let line = Line::new(&gas, &settings, &tubes).unwrap();
    let rules = SequenceSettings {
        sample_interval: 60.0,
        ..SequenceSettings::default()
    };
    let tl = deploy(&line, &line.initial_state(), &rules).unwrap();
    let tank_volume = tl.gas_drawn * R_GAS * T / (30e6 - 200e3);
    println!(
        "Canadarm: {:.3} dm^3 of tank per deployment, {:.0} s",
        tank_volume * 1e3,
        tl.duration()
    );
    let expected = 0.99 * 100e3 * 2.0 * PI * 0.165 * 0.165 * 6.0 / (30e6 - 200e3);
    assert!(rel(tank_volume, expected) < 1e-9);
    assert!((tank_volume - 4e-3).abs() / 4e-3 < 0.25);
}

/// Mission settings are checked before anything runs, naming the key.
#[test]
fn mission_settings_are_checked() {
    let line = Line::new(&GasSupply::default(), &LineSettings::default(), &links()).unwrap();
    let bad = MissionSettings {
        top_up_fraction: 0.995,
        ..MissionSettings::default()
    };
    let err = mission_budget(
        &line,
        &line.initial_state(),
        &SequenceSettings::default(),
        &bad,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        DeploymentError::OutOfRange {
            key: "mission.top_up_fraction",
            ..
        }
    ));
    let parsed: MissionSettings = toml::from_str("deployments = 3\nleak_rate = 2.5\n").unwrap();
    assert_eq!((parsed.deployments, parsed.leak_rate), (3, 2.5));
    assert!(toml::from_str::<MissionSettings>("leak = 2.5\n").is_err());
}
