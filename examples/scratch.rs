use touchdown::damper::DamperKind;
use touchdown::description::*;
use touchdown::model::one_dof::OneDofLanding;
fn main() {
    let v = Vehicle::study_leg();
    for s in Scenario::study_scenarios() {
        let l = OneDofLanding::new(&v, &s);
        let mr = l.run(&v.damper, DamperKind::Mr);
        let p = l.run(&v.damper, DamperKind::Passive);
        println!("{} {:.3} {:.3} {:.3} {:.3} {:.3} {:.3} {:?} {:?}", s.id, mr.peak_spring_n()/1e3, p.peak_spring_n()/1e3, mr.peak_total_n()/1e3, p.peak_total_n()/1e3, mr.max_stroke_m()*100., p.max_stroke_m()*100., mr.settle_s(), p.settle_s());
    }
}
