//! The study's Table 2, cell by cell: the 1-DOF model is exact.

use touchdown::damper::CmaxBasis;
use touchdown::description::{Scenario, Vehicle};
use touchdown::study::table::{STUDY_TABLE_2, TableRow, table};

const CELLS: [&str; 6] = [
    "MR spring kN",
    "passive spring kN",
    "MR total kN",
    "passive total kN",
    "MR disp cm",
    "passive disp cm",
];

fn printed(id: &str) -> [f64; 6] {
    STUDY_TABLE_2.iter().find(|r| r.id == id).unwrap().cells()
}

fn rows(basis: CmaxBasis) -> Vec<TableRow> {
    let mut vehicle = Vehicle::study_leg();
    vehicle.damper.mr.cmax_basis = basis;
    table(&vehicle, &Scenario::study_scenarios())
}

#[test]
fn all_54_cells_within_the_printed_rounding() {
    let rows = rows(CmaxBasis::KEff);
    assert_eq!(rows.len(), 9);
    let mut worst: f64 = 0.0;
    for row in &rows {
        for ((got, want), what) in row.cells().iter().zip(printed(&row.scenario.id)).zip(CELLS) {
            let d = (got - want).abs();
            worst = worst.max(d);
            assert!(
                d < 0.06,
                "{} {what}: model {got:.4}, study {want}",
                row.scenario.id
            );
        }
    }
    eprintln!("k-eff basis: largest deviation from Table 2 = {worst:.4}");
}

/// The study's printed c_max (0.85 of 2 sqrt(m k), k the leg alone) does not
/// give its own Table 2: the erratum. Passive columns do not depend on the
/// basis and still match; the MR columns miss by far more than rounding.
#[test]
fn k_basis_does_not_reproduce_the_mr_columns() {
    for row in rows(CmaxBasis::K) {
        let id = &row.scenario.id;
        let (got, want) = (row.cells(), printed(id));
        eprintln!(
            "k basis {id}: c_max {:.0} N s/m; MR total {:.1} vs printed {}",
            row.comparison.mr.c_max_ns_per_m, got[2], want[2]
        );
        assert!((row.comparison.mr.c_max_ns_per_m - 46_556.0).abs() < 0.5);
        for i in [1, 3, 5] {
            assert!((got[i] - want[i]).abs() < 0.06, "{id} {}", CELLS[i]);
        }
        // The MR touchdown spike c_max v0 is off by at least 1 kN in every row.
        assert!(
            (got[2] - want[2]).abs() > 1.0,
            "{id}: k basis unexpectedly matches MR total"
        );
        for i in [0, 4] {
            assert!((got[i] - want[i]).abs() > 0.06, "{id} {}", CELLS[i]);
        }
    }
}

/// The reductions the study reports follow from the cells.
#[test]
fn nominal_reductions() {
    let rows = rows(CmaxBasis::KEff);
    let s2 = rows.iter().find(|r| r.scenario.id == "S2").unwrap();
    // (91.1 - 55.1) / 91.1 = 39.5 %; the MR spike makes total force 28.4 % higher.
    assert!((s2.comparison.spring_reduction_pct() - 39.5).abs() < 0.1);
    assert!((s2.comparison.total_reduction_pct() + 28.4).abs() < 0.1);
}
