use touchdown::description::*;
fn main() {
    let v = Vehicle::study_leg();
    for c in touchdown::study::validation::validate(&v, &Scenario::nominal()) {
        println!("{c:?}");
    }
}
