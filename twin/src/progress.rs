//! Progress on stderr, where the results on stdout never see it: a bar drawn by indicatif
//! when stderr is a terminal, the library's throttled plain lines anywhere else (CI,
//! pipes, Slurm's output files), so a log gets a few lines rather than one per unit.

use std::io::IsTerminal as _;
use std::sync::Mutex;
use std::time::Duration;

use crawler_twin::progress::{Pace, ProgressLines};
use crawler_twin::{Progress, ProgressEvent};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

/// How this process shows progress, chosen once by what stderr is.
#[derive(Debug)]
pub enum Reporter {
    /// A bar on the terminal.
    Bar(Bars),
    /// Plain lines.
    Lines(ProgressLines<std::io::Stderr>),
}

impl Reporter {
    /// A bar if stderr is a terminal, plain lines if not.
    pub fn on_stderr() -> Self {
        if std::io::stderr().is_terminal() {
            Self::Bar(Bars::default())
        } else {
            Self::Lines(ProgressLines::new(std::io::stderr()))
        }
    }

    /// Writes `line` on stderr, above the bar if one is drawn.
    pub fn line(&self, line: &str) {
        match self {
            Self::Bar(bars) => bars.line(line),
            Self::Lines(lines) => lines.line(line),
        }
    }
}

impl Progress for Reporter {
    fn report(&self, event: &ProgressEvent<'_>) {
        match self {
            Self::Bar(bars) => bars.report(event),
            Self::Lines(lines) => lines.report(event),
        }
    }
}

/// The bar of the work going on, if any.
#[derive(Debug, Default)]
pub struct Bars {
    bar: Mutex<Option<ProgressBar>>,
}

impl Bars {
    fn report(&self, event: &ProgressEvent<'_>) {
        let mut bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        match *event {
            ProgressEvent::Started { what, total, unit } => {
                if let Some(previous) = bar.take() {
                    previous.finish_and_clear();
                }
                let new = ProgressBar::with_draw_target(total, ProgressDrawTarget::stderr())
                    .with_style(style(total.is_some(), unit))
                    .with_prefix(what.to_owned());
                if total.is_none() {
                    new.enable_steady_tick(Duration::from_millis(120));
                }
                *bar = Some(new);
            }
            ProgressEvent::Advanced { done, failed } => {
                let Some(bar) = bar.as_ref() else { return };
                // A plan's estimate may fall short: the bar grows rather than overflows.
                if bar.length().is_some_and(|length| done > length) {
                    bar.set_length(done);
                }
                bar.set_position(done);
                if failed > 0 {
                    bar.set_message(format!(", {failed} failed"));
                }
            }
            ProgressEvent::Finished => {
                if let Some(bar) = bar.take() {
                    bar.finish_and_clear();
                }
            }
        }
    }

    fn line(&self, line: &str) {
        match self.bar.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }
}

/// A bar with the count, the pace and the time left, or (with no total) a spinner with
/// the count, the pace and the time so far; the pace and the time left as the plain lines
/// give them.
fn style(with_total: bool, unit: &str) -> ProgressStyle {
    let template = if with_total {
        format!(
            "{{prefix}} [{{bar:30}}] {{pos}}/{{len}} {unit} ({{percent}} %), {{rate}}, {{left}}{{msg}}"
        )
    } else {
        format!("{{spinner}} {{prefix}}: {{pos}} {unit}, {{rate}}, {{elapsed}}{{msg}}")
    };
    let unit = unit.to_owned();
    ProgressStyle::with_template(&template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
        .with_key(
            "rate",
            move |state: &ProgressState, out: &mut dyn std::fmt::Write| {
                let _ = out.write_str(&pace(state).rate_text(&unit));
            },
        )
        .with_key(
            "left",
            |state: &ProgressState, out: &mut dyn std::fmt::Write| {
                let _ = out.write_str(&pace(state).left_text());
            },
        )
}

fn pace(state: &ProgressState) -> Pace {
    Pace {
        done: state.pos(),
        total: state.len(),
        elapsed: state.elapsed(),
    }
}
