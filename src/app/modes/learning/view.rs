//! Learning (α) as the frame sees it ([`ModeView`]): its panels, canvas and status, what it runs, and its exports (CSV tables, SVG figures, the canvas).

use super::*;

impl ModeView for LearningView {
    fn mode(&self) -> &'static dyn DynMode {
        &Learning
    }

    fn heading(&self) -> String {
        "Bernstein".into()
    }

    fn poll(&mut self) {
        self.poll_runner();
    }

    fn begin_frame(&mut self, ctx: &egui::Context, dt: f64) {
        self.shortcuts(ctx);
        if self.animating() {
            self.trials_ui.advance(dt, self.duration());
        }
        self.tour_step();
    }

    fn panel(&mut self, ui: &mut egui::Ui, base: &mut Settings) {
        self.left_panel(ui, base);
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        self.plots_panel(ui);
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        self.canvas_panel(ui);
    }

    fn status(&self, ui: &mut egui::Ui) {
        self.status_bar(ui);
    }

    fn compact(&mut self, ui: &mut egui::Ui) {
        self.compact_bar(ui);
    }

    fn runs(&self) -> u64 {
        self.loads_sent
    }

    fn update(&mut self, base: &Settings, now: f64, pointer_down: bool) {
        self.edited_duration = base.task.duration;
        if self.dirty && self.throttle.due(now, pointer_down) {
            self.send_load(base, now);
            if std::mem::take(&mut self.learn_written) {
                self.run_after_load = self.run_after_load.max(WRITTEN_TRIALS);
            }
        }
    }

    fn is_busy(&self) -> bool {
        self.is_learning()
    }

    fn wants_repaint(&self) -> bool {
        self.animating() || self.is_learning() || self.dirty || self.tour.is_some()
    }

    fn has_result(&self) -> bool {
        !self.history.is_empty()
    }

    fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The canvas after the paper's 10 trials (or the preset's), the arm at T.
    fn default_scene(&self, base: &Settings, viewport: UVec2) -> Result<Scene, String> {
        let mut session = Session4::new(base).map_err(|e| e.to_string())?;
        session.run(10).map_err(|e| e.to_string())?;
        let setup = session.setup().clone();
        let paths: Vec<TrialPath> = session.records().iter().map(|r| TrialPath::of(r)).collect();
        let ideal = session.ideal().ok().cloned();
        let model_path = session.model_signal_path().and_then(Result::ok);
        let last = session.records().last().cloned();
        let input = CanvasInput {
            setup: &setup,
            ideal: ideal.as_deref(),
            model_path: model_path.as_deref(),
            paths: &paths,
            animated: last.as_deref(),
            time: setup.duration(),
        };
        let camera = fit_camera(&setup, viewport);
        Ok(canvas_scene(&input, camera, &ViewOptions::default()))
    }

    fn export_scene(&self) -> Option<Arc<Scene>> {
        self.shown.clone()
    }

    /// The per-trial metrics of the session (one row per trial).
    fn export_csv(&self) -> Option<(String, CsvText<'_>)> {
        (!self.history.is_empty()).then(|| {
            let text: CsvText<'_> =
                Box::new(|| crate::experiments::learning::csv::metrics_csv(self.history.metrics()));
            ("bernstein-trials.csv".to_string(), text)
        })
    }

    /// The time series of the trial shown and of the ideal solution (the files of
    /// `bernstein run --csv`).
    fn export_tables(&self) -> Vec<FigureExport> {
        let mut out = Vec::new();
        let sel = self.trials_ui.selected;
        if self.history.record(sel).is_some() {
            out.push(FigureExport {
                label: format!("Trial {sel} time series CSV"),
                file: trial_file(sel),
            });
        }
        if self.loaded.as_ref().is_some_and(|l| l.ideal.is_ok()) {
            out.push(FigureExport {
                label: "Ideal solution CSV".into(),
                file: IDEAL_FILE.into(),
            });
        }
        out
    }

    fn export_table(&self, file: &str) -> Option<String> {
        use crate::experiments::learning::csv::{trial_of_file, write_ideal_csv, write_trial_csv};
        let loaded = self.loaded.as_ref()?;
        let mut out = Vec::new();
        if file == IDEAL_FILE {
            let ideal = loaded.ideal.as_ref().ok()?;
            write_ideal_csv(&mut out, &loaded.setup, ideal).ok()?;
        } else {
            let k = trial_of_file(file)?;
            let record = self.history.record(k)?;
            write_trial_csv(&mut out, &loaded.setup, record).ok()?;
        }
        String::from_utf8(out).ok()
    }

    fn export_figures(&self) -> Vec<FigureExport> {
        if self.history.is_empty() || self.loaded.is_none() {
            return Vec::new();
        }
        FIGURES
            .iter()
            .map(|(label, file, _)| FigureExport {
                label: (*label).to_string(),
                file: (*file).to_string(),
            })
            .collect()
    }

    /// The paper's figures of the session: the trials the plots show (up to the trial
    /// selected, at most [`MAX_PLOT_TRIALS`]), the error of every trial up to it.
    fn export_figure(&self, file: &str) -> Option<String> {
        let (_, _, fig) = FIGURES.iter().find(|(_, f, _)| *f == file)?;
        let loaded = self.loaded.as_ref()?;
        let sel = match self.trials_ui.selected {
            0 => self.history.len(),
            k => k,
        };
        let records = self.history.records_up_to(sel, MAX_PLOT_TRIALS);
        if records.is_empty() {
            return None;
        }
        let metrics = &self.history.metrics()[..sel.min(self.history.len())];
        let data = FigureData {
            setup: &loaded.setup,
            ideal: loaded.ideal.as_ref().ok().map(|a| a.as_ref()),
            records: &records,
            metrics,
        };
        Some(figures::svg(*fig, &data))
    }
}

/// The figures of the Export menu: label, file, which.
const FIGURES: [(&str, &str, Figure); 4] = [
    (
        "Fig. 5: endpoint paths",
        "bernstein-fig5.svg",
        Figure::Paths,
    ),
    ("Fig. 6: v_k vs v_d", "bernstein-fig6.svg", Figure::Signal),
    (
        "Fig. 7: v_x over the trials",
        "bernstein-fig7.svg",
        Figure::SignalOverTrials,
    ),
    (
        "Endpoint error per trial",
        "bernstein-error.svg",
        Figure::Error,
    ),
];

impl LearningView {
    pub(super) fn animating(&self) -> bool {
        self.trials_ui.playing && self.history.record(self.trials_ui.selected).is_some()
    }
}
