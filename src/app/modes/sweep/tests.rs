use super::map::W;
use super::*;
use crate::app::job_view::JobView;
use crate::app::mode_view::{ModeRequest, ModeView};

fn small() -> SweepParams {
    SweepParams {
        x: Axis::new(Param::Kappa, 5.0, 20.0, Scale::Log, 3),
        y: Axis::new(Param::Phi, 5.0, 20.0, Scale::Log, 2),
        trials: 2,
        ..default_params()
    }
}

/// The app's view of the small map, run to the end (inline).
fn finished_view(s: &Settings) -> JobView<SweepView> {
    let mut v = JobView::<SweepView>::new(s, false);
    v.params = small();
    v.update(s, 0.0, false);
    for _ in 0..20 {
        v.poll();
    }
    v
}

#[test]
fn a_click_on_a_cell_asks_to_learn_with_its_gains() {
    let s = presets::paper();
    let mut v = finished_view(&s);
    let o = v.outcome().cloned().unwrap();
    assert!(o.is_complete());
    // Outside the map: nothing.
    assert!(!v.click([-0.1, 0.1]));
    assert_eq!(v.take_request(), None);
    v.click(cell_centre(&o.params, 2, 1));
    let Some(ModeRequest::Learn { settings, trials }) = v.take_request() else {
        panic!("no request");
    };
    assert_eq!(trials, 2);
    assert_eq!(settings.gains.stiffness, 20.0);
    assert_eq!(*settings, o.settings_of(2, 1));
    assert_eq!(v.take_request(), None, "taken once");
    // Hover: the cell's numbers.
    assert!(SweepView.hovers(&o, cell_centre(&o.params, 0, 0)));
    assert!(!SweepView.hovers(&o, [W + 0.01, 0.1]));
}

#[test]
fn changing_the_metric_recolours_without_running_again() {
    let s = presets::paper();
    let mut v = finished_view(&s);
    let jobs = v.submitted();
    v.params.metric = Metric::VErr;
    v.update(&s, 1.0, false);
    assert_eq!(v.submitted(), jobs);
    let o = v.outcome().cloned().unwrap();
    let a = SweepView.scene(&o, &small(), false);
    let b = SweepView.scene(&o, &v.params, false);
    assert_ne!(a.polylines, b.polylines);
}

#[test]
fn the_grid_goes_into_the_link_and_back() {
    let mut p = small();
    p.metric = Metric::TrialsTo;
    p.threshold = 2.5e-5;
    let link = SweepView.params_link(&p).unwrap();
    assert!(!link.contains(['&', '=', '#', '%', ' ']), "{link}");
    let back = SweepView.params_from_link(&link).unwrap();
    assert_eq!(back, p);
    assert_eq!(back.metric, Metric::TrialsTo);
    for bad in [
        "",
        "kappa:1:2:log:3",
        "kappa:2:1:log:3,phi:1:2:log:3,10,0.0001,final",
    ] {
        assert!(SweepView.params_from_link(bad).is_none(), "{bad}");
    }
    // Through the app's link: the fragment carries it, a view takes it.
    let s = presets::paper();
    let frag = crate::app::fragment(&s, "sweep", Some(&link));
    assert_eq!(
        crate::urlstate::mode_params(&frag).as_deref(),
        Some(link.as_str())
    );
    let (settings, notes) = crate::urlstate::from_fragment(&frag);
    assert_eq!(settings, s);
    assert!(notes.is_empty(), "{notes:?}");
    let mut v = JobView::<SweepView>::new(&s, false);
    assert!(v.set_link_params(&link));
    assert_eq!(v.params, p);
    assert_eq!(v.link_params(), Some(link));
}

#[test]
fn the_map_has_a_band_per_cell_the_bar_and_the_paper_ring() {
    let s = presets::paper();
    let o = crate::experiments::sweep::sweep(&s, &small()).unwrap();
    let scene = map_scene(&o, Metric::Final);
    let bands = scene
        .polylines
        .iter()
        .filter(|l| l.width_m.is_some())
        .count();
    assert_eq!(bands, 6 + 64);
    // κ = 10 and Φ = 10 lie on this map.
    assert!(scene.markers.iter().any(|m| m.outline_width_px > 2.0));
    assert_eq!(
        cell_at(&o.params, cell_centre(&o.params, 1, 1)),
        Some((1, 1))
    );
    let tick_label = crate::experiments::sweep::png::number;
    assert_eq!(tick_label(0.5), "0.5");
    assert_eq!(tick_label(100.0), "100");
    assert_eq!(tick_label(1e-5), "1e-5");
}
