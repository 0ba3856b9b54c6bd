//! The world is not the model: a true arm that differs from it, sensor noise, forces from
//! outside and the robust options of learning. Structural properties, through the public
//! API: the paper's world is untouched, learning finds the *true* arm's ideal signal, the
//! model-based contrast does not survive a model error, repeating disturbances are learned
//! away and trial-varying ones are not, noise is seeded and fresh every trial.

use bernstein::sim::paper::contrast::{self, ContrastSettings};
use bernstein::sim::paper::ideal::model_ideal_signal;
use bernstein::sim::paper::world::TrialWorld;
use bernstein::sim::task::reality::PlantError;
use bernstein::sim::{IdealSolution, Session4, Settings, Setup, TrialMetrics, task::presets};

/// The paper's preset.
fn paper() -> Settings {
    presets::paper()
}

fn with_error(spec: &str) -> Settings {
    let mut s = paper();
    s.plant.error = spec.parse().unwrap();
    s
}

fn learn(s: &Settings, trials: usize) -> (Session4, Vec<TrialMetrics>) {
    let mut session = Session4::new(s).unwrap();
    session.run(trials).unwrap();
    let m = session.metrics().to_vec();
    (session, m)
}

/// RMS over time of the distance between two signals [N].
fn rms_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let s: f64 = a
        .iter()
        .zip(b)
        .map(|(p, q)| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2))
        .sum();
    (s / a.len() as f64).sqrt()
}

fn signal(session: &Session4) -> Vec<[f64; 2]> {
    session.next_signal().iter().map(|v| [v.x, v.y]).collect()
}

#[test]
fn the_paper_world_is_untouched_by_the_new_tables() {
    // Explicitly zero errors, noise and disturbances, γ = 0: the same trials, bit for bit,
    // and the same preset when written out.
    let base = paper();
    let mut zero = base.clone();
    zero.plant.error = "mass=0%,length=[0,0,0,0]".parse().unwrap();
    zero.plant.seed = 7;
    zero.noise.seed = 3;
    zero.learning.forgetting = 0.0;
    assert!(zero.is_paper_world());
    assert_eq!(
        toml::to_string(&zero).unwrap(),
        toml::to_string(&base).unwrap()
    );
    let (a, ma) = learn(&base, 3);
    let (b, mb) = learn(&zero, 3);
    assert_eq!(ma, mb);
    assert_eq!(signal(&a), signal(&b));
    assert!(model_ideal_signal(b.setup()).is_none());
}

#[test]
fn learning_finds_the_true_arms_ideal_signal_not_the_models() {
    let s = with_error("mass=+20%");
    let (session, m) = learn(&s, 20);
    let truth: &IdealSolution<4> = session.ideal().unwrap();
    let model = session.model_ideal().unwrap().unwrap();
    let gap = rms_diff(&truth.v, &model.v);
    assert!(gap > 1e-3, "the two ideal signals differ: {gap}");
    let v = signal(&session);
    let to_true = rms_diff(&v, &truth.v);
    let to_model = rms_diff(&v, &model.v);
    assert!(
        to_true < 0.1 * gap && to_model > 0.5 * gap,
        "|v - v_d,true| {to_true}, |v - v_d,model| {to_model}, gap {gap}"
    );
    // The metric the session reports is against the true one and falls trial by trial.
    let e: Vec<f64> = m.iter().map(|m| m.rms_v_err.unwrap()).collect();
    assert!(e[19] < 0.1 * e[0], "{e:?}");
    assert!((e[19] - to_true).abs() < 1e-12);
}

#[test]
fn the_model_based_contrast_needs_the_model_and_learning_does_not() {
    let exact = paper();
    let wrong = with_error("mass=+20%");
    let cs = ContrastSettings::default();
    let ct = |s: &Settings| {
        let exp = Setup::<4>::new(s).unwrap();
        contrast::run(&exp, None, &cs)
            .unwrap()
            .summary
            .arm_endpoint_error_rms
    };
    let (with_model, without) = (ct(&exact), ct(&wrong));
    // With the exact model, computed torque tracks the IK path to integration error.
    assert!(with_model < 1e-6, "{with_model}");
    assert!(without > 1000.0 * with_model, "{without} vs {with_model}");
    let (_, m) = learn(&wrong, 20);
    let ilc = m[19].rms_pos_err;
    assert!(ilc < 1e-4, "ILC after 20 trials: {ilc} m");
    assert!(ilc < without, "ILC {ilc} m, computed torque {without} m");
}

#[test]
fn length_errors_and_curl_fields_are_learned_through_the_nominal_jacobian() {
    for (what, s) in [
        ("length=+2%", with_error("length=+2%,mass=-10%")),
        ("curl=10", {
            let mut s = paper();
            s.disturbance.curl = 10.0;
            s
        }),
    ] {
        let (session, m) = learn(&s, 20);
        let truth = session.ideal().unwrap();
        let model = session.model_ideal().unwrap().unwrap();
        let gap = rms_diff(&truth.v, &model.v);
        let to_true = rms_diff(&signal(&session), &truth.v);
        assert!(to_true < 0.1 * gap, "{what}: {to_true} of {gap}");
        assert!(
            m[19].rms_pos_err < 0.05 * m[0].rms_pos_err,
            "{what}: {} → {}",
            m[0].rms_pos_err,
            m[19].rms_pos_err
        );
    }
}

#[test]
fn a_repeating_disturbance_is_learned_away_and_a_trial_varying_one_is_not() {
    let mut constant = paper();
    constant.disturbance.constant = [1.0, 0.0];
    let mut random = paper();
    random.disturbance.random = 1.0;
    random.disturbance.seed = 5;
    let (_, mc) = learn(&constant, 20);
    let (_, mr) = learn(&random, 20);
    // The constant force: learning finds v_d − F and takes the error away, by more than
    // three orders of magnitude in 20 trials (the first sample of v never changes, as
    // Δẋ(0) = 0, so v_k(0) stays 0 while v_d(0) − F is not).
    assert!(
        mc[19].rms_pos_err < 1e-3 * mc[0].rms_pos_err,
        "{} → {}",
        mc[0].rms_pos_err,
        mc[19].rms_pos_err
    );
    // The random one: each trial's force is new, and what was learned from the last one
    // does not remove it: no late trial comes within a tenth of the first.
    let late = mr[10..]
        .iter()
        .map(|m| m.rms_pos_err)
        .fold(f64::INFINITY, f64::min);
    assert!(
        late > 0.1 * mr[0].rms_pos_err,
        "random {late}, first {}",
        mr[0].rms_pos_err
    );
}

#[test]
fn noise_is_seeded_fresh_every_trial_and_reported_beside_the_truth() {
    let mut s = paper();
    s.noise.x = 1e-4;
    s.noise.x_dot = 1e-3;
    s.noise.seed = 1;
    let exp = Setup::<4>::new(&s).unwrap();
    let (w1, w1b, w2) = (
        TrialWorld::draw(&exp, 1).unwrap(),
        TrialWorld::draw(&exp, 1).unwrap(),
        TrialWorld::draw(&exp, 2).unwrap(),
    );
    assert_eq!(w1.noise_x, w1b.noise_x);
    assert_ne!(w1.noise_x, w2.noise_x);
    assert_ne!(w1.noise_x_dot, w2.noise_x_dot);
    let (_, a) = learn(&s, 4);
    let (_, b) = learn(&s, 4);
    assert_eq!(a, b);
    s.noise.seed = 2;
    let (_, c) = learn(&s, 4);
    assert_ne!(a, c);
    // What the sensor sees is the truth plus noise of σ per axis: its mean square is the
    // true one plus 2σ², up to the cross term 2⟨Δx, n⟩, whose standard deviation over the
    // N samples is about 2 · rms|Δx| · σ / √N (six of those allowed) and the spread of
    // the noise's own mean square (30 % of 2σ²: N = 2001 gives about 3 %).
    let (sigma, n) = (s.noise.x, (exp.steps + 1) as f64);
    for m in &a {
        let (measured, truth) = (m.rms_pos_err_measured.unwrap(), m.rms_pos_err);
        let excess = measured * measured - truth * truth;
        let tol = 6.0 * 2.0 * truth * sigma / n.sqrt() + 0.3 * 2.0 * sigma * sigma;
        assert!(
            (excess - 2.0 * sigma * sigma).abs() < tol,
            "trial {}: {excess:e} vs {:e} ± {tol:e}",
            m.trial,
            2.0 * sigma * sigma
        );
    }
}

#[test]
fn forgetting_and_the_q_filter_bound_what_noise_accumulates() {
    let mut noisy = paper();
    noisy.noise.x_dot = 5e-3;
    noisy.noise.seed = 11;
    let mut robust = noisy.clone();
    robust.learning.q_filter_hz = Some(5.0);
    let mut forget = noisy.clone();
    forget.learning.forgetting = 0.05;
    let (s_noisy, _) = learn(&noisy, 30);
    let (s_robust, _) = learn(&robust, 30);
    let (s_forget, _) = learn(&forget, 30);
    let truth = s_noisy.ideal().unwrap();
    // The high-frequency part of the learned signal, against the ideal: noise piles up
    // in the paper's law, the Q-filter keeps it out.
    let rough = |s: &Session4| {
        let v = signal(s);
        let d: Vec<[f64; 2]> = v
            .iter()
            .zip(&truth.v)
            .map(|(a, b)| [a[0] - b[0], a[1] - b[1]])
            .collect();
        let jumps: f64 = d
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2))
            .sum();
        (jumps / d.len() as f64).sqrt()
    };
    let (rn, rr, rf) = (rough(&s_noisy), rough(&s_robust), rough(&s_forget));
    assert!(rr < 0.2 * rn, "Q-filter {rr} vs {rn}");
    assert!(rf < rn, "forgetting {rf} vs {rn}");
}

#[test]
fn bad_worlds_are_refused_naming_the_field() {
    for (setup, field) in [
        (
            Box::new(|s: &mut Settings| s.noise.x = -1e-3) as Box<dyn Fn(&mut Settings)>,
            "noise.x",
        ),
        (Box::new(|s| s.noise.x_dot = f64::NAN), "noise.x_dot"),
        (
            Box::new(|s| s.disturbance.curl = f64::INFINITY),
            "disturbance.curl",
        ),
        (
            Box::new(|s| s.learning.forgetting = 1.0),
            "learning.forgetting",
        ),
        (
            Box::new(|s| s.learning.q_filter_hz = Some(1000.0)),
            "learning.q_filter_hz",
        ),
        (
            Box::new(|s| s.plant.error = "mass=[+1%,0]".parse::<PlantError>().unwrap()),
            "plant.error",
        ),
    ] {
        let mut s = paper();
        setup(&mut s);
        let e = Setup::<4>::new(&s).unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    // A preset table with a key of no meaning, or a bad spec, is refused when read.
    for (table, says) in [
        ("[noise]\nsigma = 1.0\n", "sigma"),
        ("[plant]\nerror = \"mass=+20\"\n", "percentage"),
    ] {
        let text = toml::to_string(&paper()).unwrap() + table;
        let e = toml::from_str::<Settings>(&text).unwrap_err().to_string();
        assert!(e.contains(says), "{table}: {e}");
    }
}

#[test]
fn handwriting_learns_on_a_heavier_arm_and_its_noise_is_seeded() {
    use bernstein::sim::paper::handwriting::HandwritingRun;
    use bernstein::sim::task::handwriting_presets;
    let base = handwriting_presets::default_settings();
    let mut heavy = base.clone();
    heavy.plant.error = "mass=+20%".parse().unwrap();
    let mut a = HandwritingRun::new(&base).unwrap();
    let mut b = HandwritingRun::new(&heavy).unwrap();
    // The true arm's ideal signal is another (gravity and inertia are 20 % larger).
    let gap = rms_diff3(&a.ideal.v, &b.ideal.v);
    assert!(gap > 1e-3, "{gap}");
    a.run(10).unwrap();
    b.run(10).unwrap();
    let (ma, mb) = (a.metrics(), b.metrics());
    assert!(
        mb[9].rms_tangential_err < 0.01 * mb[0].rms_tangential_err,
        "{mb:?}"
    );
    assert!(mb[9].rms_v_err < 0.2 * mb[0].rms_v_err);
    assert_ne!(ma[9], mb[9]);
    // Noise on the force sensor: seeded and fresh every trial; learning still works.
    let mut noisy = base.clone();
    noisy.noise.force = 0.05;
    noisy.noise.x_dot = 1e-3;
    noisy.noise.seed = 2;
    let run = |s: &bernstein::sim::task::handwriting::HandwritingSettings| {
        let mut r = HandwritingRun::new(s).unwrap();
        r.run(5).unwrap();
        r.metrics()
    };
    let (n1, n2) = (run(&noisy), run(&noisy));
    assert_eq!(n1, n2);
    noisy.noise.seed = 3;
    assert_ne!(run(&noisy), n1);
    assert!(n1[4].rms_tangential_err < 0.1 * n1[0].rms_tangential_err);
}

fn rms_diff3(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let s: f64 = a
        .iter()
        .zip(b)
        .map(|(p, q)| (0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>())
        .sum();
    (s / a.len() as f64).sqrt()
}
