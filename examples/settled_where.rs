use monster_mash::cli::inflate::settle_depth;
use monster_mash::clock::NoClock;
use monster_mash::fuzz::characters::character;
use monster_mash::mesh::crease::{dihedral_angles, seam_membership};
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::solver::SolverParams;
fn main() {
    let s: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let c = character(s);
    for p in &c.sketch.parts {
        println!("part {} {} pts", p.name, p.points.len());
    }
    let rec = reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock).unwrap();
    let rest = rec.model.clone();
    let (solver, info) = settle_depth(rec.model, SolverParams::default(), &NoClock).unwrap();
    println!("{info}");
    let m = solver.posed_model();
    let seam_of = seam_membership(&m);
    let mut n = 0;
    let mut by_part = std::collections::BTreeMap::new();
    for (a, b, ang) in dihedral_angles(&m.positions, &m.faces) {
        if ang > 150.0 {
            n += 1;
            let pa = m.parts[m.vertex_part[a as usize] as usize].name.clone();
            *by_part
                .entry((
                    pa.clone(),
                    format!("{:?}", m.vertex_role[a as usize]),
                    format!("{:?}", m.vertex_role[b as usize]),
                ))
                .or_insert(0) += 1;
            if n <= 6 {
                let d = |v: u32| {
                    let p = m.positions[v as usize];
                    let r = rest.positions[v as usize];
                    format!(
                        "v{v} ({:.1},{:.1},{:.1}) rest ({:.1},{:.1},{:.1}) {:?} {} s{}",
                        p.x,
                        p.y,
                        p.z,
                        r.x,
                        r.y,
                        r.z,
                        m.vertex_role[v as usize],
                        m.parts[m.vertex_part[v as usize] as usize].name,
                        seam_of[v as usize] as i64
                    )
                };
                println!("  {ang:.1}: {} | {}", d(a), d(b));
            }
        }
    }
    println!("{n} edges >150: {by_part:?}");
}
