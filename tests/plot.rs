//! `touchdown plot`: the study's figures and a campaign's histograms as SVG,
//! drawn from the numbers the other commands print, the same bytes each time.

mod common;

use common::touchdown;

#[test]
fn plots_are_the_studys_figures_and_repeat_to_the_byte() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let rows = p("rows.csv");
    common::batch_rows(&rows, 300, &[]);
    for run in ["a", "b"] {
        let out = touchdown(&[
            "plot",
            "--out",
            p(run).to_str().unwrap(),
            "--rows",
            rows.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 7);
    }
    let names = [
        "figure-1-peak-spring-force.svg",
        "figure-2-time-histories.svg",
        "figure-3-passive-sweep.svg",
        "campaign-peak-leg-loads.svg",
        "spencer-1997-loops.svg",
        "leg-device-loops.svg",
        "spencer-1997-vs-measured.svg",
    ];
    for name in names {
        let a = std::fs::read_to_string(p("a").join(name)).unwrap();
        let b = std::fs::read_to_string(p("b").join(name)).unwrap();
        assert_eq!(a, b, "{name} differs between two runs");
        assert!(
            a.starts_with("<svg") && a.trim_end().ends_with("</svg>"),
            "{name}"
        );
    }
    let read = |name: &str| std::fs::read_to_string(p("a").join(name)).unwrap();
    // Figure 1: the nine scenarios on the axis; figure 3: the study's six
    // coefficients, each labelled, and the MR point.
    // (plotters writes each text element's content on a line of its own.)
    let texts = |svg: &str| -> Vec<String> { svg.lines().map(|l| l.trim().to_string()).collect() };
    let f1 = texts(&read(names[0]));
    for id in ["S1", "S5", "S9"] {
        assert!(f1.iter().any(|t| t == id), "{id}");
    }
    let f3 = texts(&read(names[2]));
    for c in ["500", "5000", "15000", "25000", "35000", "46556"] {
        assert!(f3.contains(&format!("c = {c}")), "c = {c}");
    }
    assert!(f3.iter().any(|t| t == "skyhook MR"));
    assert!(read(names[3]).contains("300 samples"));
    // The loops: Spencer's four voltages, the leg's four devices, each with
    // the work of its cycle.
    let loops = texts(&read(names[4]));
    for volts in ["0 V", "0.75 V", "1.5 V", "2.25 V"] {
        assert!(
            loops
                .iter()
                .any(|t| t.starts_with(&format!("{volts}: ")) && t.ends_with("J per cycle")),
            "{volts}"
        );
    }
    let measured = texts(&read(names[6]));
    assert!(measured.iter().any(|t| t == "measured"));
    assert!(
        measured.iter().any(
            |t| t.starts_with("Spencer (1997), published parameters: normalised RMS error 0.2")
        )
    );
    let leg = texts(&read(names[5]));
    for device in ["viscous", "Bingham", "Bouc-Wen", "Spencer"] {
        assert!(leg.iter().any(|t| t.starts_with(device)), "{device}");
    }
    // A missing rows file: exit 2, nothing written.
    let out = touchdown(&[
        "plot",
        "--out",
        p("c").to_str().unwrap(),
        "--rows",
        p("none.csv").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!p("c").exists());
}
