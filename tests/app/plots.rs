//! Every plot of every mode (and each of Learning's tabs) as a reader sees it: both axes
//! carry tick labels, each axis says its unit (in its label, "t [s]"; on every tick,
//! "0.1 mm"; or it counts, with whole-number ticks), and no legend hides data.
//!
//! What is checked is what the frame painted (egui's shapes): the tick labels are the
//! texts beside each plot's data area, the data are the lines, dashes and dots clipped
//! to it (not the grid lines and rules that span it), a legend is the plot's caption
//! ([`bernstein::ui::plot::chart::PlotRecord`]) or a box painted over its data area
//! (egui_plot's own legend). The checker's own test shows it refusing a plot without
//! y ticks, without a unit and with a legend over its line.
#![cfg(feature = "app")]

use bernstein::app::job_mode_view::JobModeView;
use bernstein::app::job_view::JobView;
use bernstein::app::modes::compare::CompareView;
use bernstein::app::{AppInit, BernsteinApp};
use bernstein::registry;
use bernstein::sim::task::presets;
use bernstein::ui::plot::Chart;
use bernstein::ui::plot::chart::{PlotRecord, Units, records};
use egui::epaint::Shape;
use egui::{Pos2, Rect};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use crate::common::app::{settle, settle_mode};

/// What one frame painted, as the checks read it.
#[derive(Default)]
struct Painted {
    /// Unrotated texts: where and what.
    texts: Vec<(Rect, String)>,
    /// Each shape's clip rectangle and its segments (a dot is a segment of length 0).
    segments: Vec<(Rect, [Pos2; 2])>,
    /// Filled rectangles: where, and the clip they were painted with.
    boxes: Vec<(Rect, Rect)>,
}

impl Painted {
    fn of(output: &egui::FullOutput) -> Self {
        let mut p = Painted::default();
        for c in &output.shapes {
            p.add(c.clip_rect, &c.shape);
        }
        p
    }

    fn add(&mut self, clip: Rect, shape: &Shape) {
        match shape {
            Shape::Vec(v) => v.iter().for_each(|s| self.add(clip, s)),
            Shape::Text(t) if t.angle == 0.0 => {
                let rect = t.galley.rect.translate(t.pos.to_vec2());
                self.texts.push((rect, t.galley.text().to_string()));
            }
            Shape::Path(path) => {
                let pts = &path.points;
                for w in pts.windows(2) {
                    self.segments.push((clip, [w[0], w[1]]));
                }
                if path.closed && pts.len() > 2 {
                    self.segments.push((clip, [pts[pts.len() - 1], pts[0]]));
                }
            }
            Shape::LineSegment { points, .. } => self.segments.push((clip, *points)),
            Shape::Circle(c) => self.segments.push((clip, [c.center, c.center])),
            Shape::Rect(r) if r.fill.a() > 0 => self.boxes.push((r.rect, clip)),
            _ => {}
        }
    }
}

fn near(a: Rect, b: Rect) -> bool {
    (a.min - b.min).length() < 0.6 && (a.max - b.max).length() < 0.6
}

/// Whether `p` lies on the boundary of `r` (within 1.5 points).
fn on_edge(r: Rect, p: Pos2) -> bool {
    [p.x - r.min.x, r.max.x - p.x, p.y - r.min.y, r.max.y - p.y]
        .iter()
        .any(|d| d.abs() < 1.5)
}

/// Whether a tick label says its unit: a number, a space, a unit of letters ("0.1 mm").
fn has_unit(tick: &str) -> bool {
    tick.split_once(' ').is_some_and(|(n, u)| {
        n.parse::<f64>().is_ok() && !u.is_empty() && u.chars().all(char::is_alphabetic)
    })
}

/// What is wrong with the plot `r` as painted in `p`.
fn plot_problems(r: &PlotRecord, p: &Painted) -> Vec<String> {
    let mut out = Vec::new();
    let f = r.frame;
    let inside = |rect: &Rect| r.outer.expand(1.0).contains(rect.center());
    let y_ticks: Vec<&str> = p
        .texts
        .iter()
        .filter(|(rect, t)| {
            !t.is_empty()
                && inside(rect)
                && rect.max.x <= f.min.x + 2.0
                && f.y_range().expand(2.0).contains(rect.center().y)
        })
        .map(|(_, t)| t.as_str())
        .collect();
    let x_ticks: Vec<&str> = p
        .texts
        .iter()
        .filter(|(rect, t)| {
            !t.is_empty()
                && *t != r.axes[0].label
                && inside(rect)
                && rect.min.y >= f.max.y - 2.0
                && f.x_range().expand(2.0).contains(rect.center().x)
        })
        .map(|(_, t)| t.as_str())
        .collect();
    for (name, axis, ticks) in [("x", &r.axes[0], x_ticks), ("y", &r.axes[1], y_ticks)] {
        if ticks.len() < 2 {
            out.push(format!(
                "{name} axis: {} tick labels {ticks:?}",
                ticks.len()
            ));
        }
        let ok = match axis.units {
            Units::Label => axis
                .label
                .split_once('[')
                .is_some_and(|(_, u)| u.len() > 1 && u.ends_with(']')),
            Units::Ticks => ticks.iter().all(|t| has_unit(t)),
            Units::Count => ticks.iter().all(|t| t.parse::<u64>().is_ok()),
        };
        if !ok {
            out.push(format!(
                "{name} axis `{}` does not say its unit ({:?}; ticks {ticks:?})",
                axis.label, axis.units
            ));
        }
    }
    // Legends: the caption, and any box painted over the data area but not with it.
    let mut legends: Vec<Rect> = r.caption.into_iter().collect();
    legends.extend(
        p.boxes
            .iter()
            .filter(|(b, clip)| !near(*clip, f) && f.expand(1.0).contains_rect(*b))
            .map(|(b, _)| *b),
    );
    if legends.is_empty() {
        out.push("no legend".into());
    }
    // The data: what is clipped to the data area, but the lines across all of it (the
    // grid, rules at a value).
    let data = p
        .segments
        .iter()
        .filter(|(clip, s)| near(*clip, f) && !(on_edge(f, s[0]) && on_edge(f, s[1])));
    for (_, [a, b]) in data {
        let steps = ((*b - *a).length().ceil() as usize).max(1);
        let hidden = (0..=steps)
            .map(|i| a.lerp(*b, i as f32 / steps as f32))
            .find(|q| f.contains(*q) && legends.iter().any(|l| l.shrink(0.5).contains(*q)));
        if let Some(q) = hidden {
            out.push(format!("a legend hides data at {q:?}"));
            break;
        }
    }
    out
}

/// Every problem of the plots of the harness's last frame, each named by `what` and the
/// plot's id; and how many plots there were.
fn problems(ctx: &egui::Context, output: &egui::FullOutput, what: &str) -> (Vec<String>, usize) {
    let painted = Painted::of(output);
    let plots = records(ctx);
    let found = plots
        .iter()
        .flat_map(|r| {
            plot_problems(r, &painted)
                .into_iter()
                .map(move |e| format!("{what}, {}: {e}", r.id))
        })
        .collect();
    (found, plots.len())
}

/// Checks the plots drawn now, expecting `n` of them.
fn check(h: &Harness<'_, BernsteinApp>, what: &str, n: usize, found: &mut Vec<String>) {
    let (p, count) = problems(&h.ctx, h.output(), what);
    if count != n {
        found.push(format!("{what}: {count} plots, expected {n}"));
    }
    found.extend(p);
}

#[test]
fn every_plot_has_ticks_with_units_and_a_legend_that_hides_no_data() {
    // Five trials, as the reference image of the whole window.
    let app = BernsteinApp::from_init(AppInit::new(presets::paper(), false)).with_trials(5);
    let mut h =
        crate::common::app::harness([1280.0, 800.0], crate::common::app::render_state(), app);
    settle(&mut h, 60);
    let mut found = Vec::new();
    // Learning (α): the error per trial beside each tab's plots.
    check(&h, "learning, Fig. 6", 3, &mut found);
    for (tab, what) in [
        ("v over trials (Fig. 7)", "learning, Fig. 7, v_x"),
        ("v_y", "learning, Fig. 7, v_y"),
        ("q_k vs q_d", "learning, joints"),
        ("log k", "learning, joints, log k"),
    ] {
        h.get_by_label(tab).click();
        h.run_steps(3);
        check(&h, what, 2, &mut found);
    }
    // Fifteen trials: errors over more decades.
    h.get_by_label("Run").click();
    settle(&mut h, 60);
    assert_eq!(h.state().trial_count(), 15);
    check(&h, "learning, 15 trials, joints, log k", 2, &mut found);
    h.get_by_label("log k").click();
    h.get_by_label("v_k vs v_d (Fig. 6)").click();
    h.run_steps(3);
    check(&h, "learning, 15 trials, Fig. 6", 3, &mut found);
    // The comparison and the gain map small, as in their snapshots.
    let s = h.state().settings().clone();
    let compare = CompareView::default().snapshot_params(&s);
    h.state_mut()
        .view_as_mut::<JobView<CompareView>>()
        .expect("the comparison")
        .params = compare;
    crate::snapshot::small_gain_map(&mut h);
    let mut modes = 0;
    for entry in registry::modes().filter(|e| e.key() != registry::default_key()) {
        h.get_by_label(entry.label()).click();
        settle_mode(&mut h, 600);
        h.run_steps(3);
        let (p, n) = problems(&h.ctx, h.output(), entry.key());
        if n == 0 {
            found.push(format!("{}: no plots", entry.key()));
        }
        found.extend(p);
        modes += 1;
    }
    assert!(modes >= 7, "{modes} modes");
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// A plot of a line across its whole data area, as `chart` makes it, alone in a harness.
fn lone_plot(chart: fn() -> Chart<'static>) -> Vec<String> {
    let mut h = Harness::builder()
        .with_size([400.0, 300.0])
        .build_ui(move |ui| {
            chart().show(ui, |p| {
                let line: Vec<[f64; 2]> = (0..=50).map(|i| [f64::from(i), f64::from(i)]).collect();
                p.line(egui_plot::Line::new("a rising line", line));
            });
        });
    h.run_steps(4);
    problems(&h.ctx, h.output(), "lone").0
}

#[test]
fn the_check_refuses_missing_ticks_a_missing_unit_and_a_legend_over_data() {
    let good = || Chart::new("good", "t [s]", "v [N]").caption(&[(egui::Color32::RED, "v", false)]);
    assert_eq!(lone_plot(good), Vec::<String>::new());
    let without_y_ticks = || {
        Chart::new("no_ticks", "t [s]", "v [N]")
            .caption(&[(egui::Color32::RED, "v", false)])
            .with(|p| p.y_axis_formatter(|_, _| String::new()))
    };
    let e = lone_plot(without_y_ticks);
    assert!(
        e.len() == 1 && e[0].contains("y axis: 0 tick labels"),
        "{e:?}"
    );
    let without_unit =
        || Chart::new("no_unit", "t [s]", "v").caption(&[(egui::Color32::RED, "v", false)]);
    let e = lone_plot(without_unit);
    assert!(
        e.len() == 1 && e[0].contains("y axis `v` does not say its unit"),
        "{e:?}"
    );
    // egui_plot's own legend in the top right corner, where the line ends.
    let legend_over_data = || {
        Chart::new("legend", "t [s]", "v [N]")
            .with(|p| p.legend(egui_plot::Legend::default().position(egui_plot::Corner::RightTop)))
    };
    let e = lone_plot(legend_over_data);
    assert!(
        e.len() == 1 && e[0].contains("a legend hides data"),
        "{e:?}"
    );
    let without_legend = || Chart::new("bare", "t [s]", "v [N]");
    assert_eq!(
        lone_plot(without_legend),
        vec!["lone, bare: no legend".to_string()]
    );
}
