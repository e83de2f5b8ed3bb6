use monster_mash::cli::inflate::settle_depth;
use monster_mash::clock::NoClock;
use monster_mash::fuzz::characters::character;
use monster_mash::mesh::crease::dihedral_angles;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::solver::SolverParams;
use std::collections::BTreeMap;
fn main() {
    let a: Vec<u64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let mut cat: BTreeMap<String, usize> = BTreeMap::new();
    let (mut models, mut folded) = (0, 0);
    for s in a[0]..a[0] + a[1] {
        let c = character(s);
        let Ok(rec) = reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock)
        else {
            continue;
        };
        let rest = rec.model.clone();
        let Ok((solver, _)) = settle_depth(rec.model, SolverParams::default(), &NoClock) else {
            continue;
        };
        let m = solver.posed_model();
        models += 1;
        let mut any = false;
        for (x, y, ang) in dihedral_angles(&m.positions, &m.faces) {
            if ang <= 150.0 {
                continue;
            }
            any = true;
            let fs: Vec<[u32; 3]> = m
                .faces
                .iter()
                .filter(|f| f.contains(&x) && f.contains(&y))
                .copied()
                .collect();
            let flat = fs
                .iter()
                .filter(|f| f.iter().all(|&v| rest.positions[v as usize].z == 0.0))
                .count();
            // same xy side?
            let (px, py) = (
                m.positions[x as usize].truncate(),
                m.positions[y as usize].truncate(),
            );
            let side = |f: &[u32; 3]| {
                let o = *f.iter().find(|&&v| v != x && v != y).unwrap();
                (py - px)
                    .perp_dot(m.positions[o as usize].truncate() - px)
                    .signum()
            };
            let same = fs.len() == 2 && side(&fs[0]) == side(&fs[1]);
            let parts: std::collections::BTreeSet<u32> = fs
                .iter()
                .flat_map(|f| f.iter().map(|&v| m.vertex_part[v as usize]))
                .collect();
            let rest_ang = dihedral_angles(&rest.positions, &rest.faces)
                .into_iter()
                .find(|e| (e.0 == x && e.1 == y) || (e.0 == y && e.1 == x))
                .map(|e| e.2)
                .unwrap_or(-1.0);
            if flat == 1 && std::env::var("SHOW").is_ok() {
                let d = |v: u32| {
                    format!(
                        "v{v}:{:?}:{}:z{:.1}/r{:.1}",
                        m.vertex_role[v as usize],
                        m.parts[m.vertex_part[v as usize] as usize].name,
                        m.positions[v as usize].z,
                        rest.positions[v as usize].z
                    )
                };
                println!("seed {s} edge {} {} ang {ang:.0}", d(x), d(y));
                for f in &fs {
                    let o = *f.iter().find(|&&v| v != x && v != y).unwrap();
                    println!("    third {}", d(o));
                }
                for sm in &m.seams {
                    if sm.closed.contains(&x) || sm.vertices.contains(&x) {
                        println!(
                            "    seam child {} host {} {:?} x in closed {}",
                            m.parts[sm.child].name,
                            m.parts[sm.host].name,
                            sm.side,
                            sm.closed.contains(&x)
                        );
                    }
                }
            }
            let k = format!(
                "flat{flat} sameside{same} parts{} restang{}",
                parts.len(),
                (rest_ang / 30.0).floor() * 30.0
            );
            *cat.entry(k).or_insert(0) += 1;
        }
        if any {
            folded += 1;
        }
    }
    println!("{models} models, {folded} folded");
    for (k, v) in cat {
        println!("{v:6} {k}");
    }
}
