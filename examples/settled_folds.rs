use monster_mash::cli::inflate::settle_depth;
use monster_mash::clock::NoClock;
use monster_mash::fuzz::characters::character;
use monster_mash::mesh::crease::dihedral_angles;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::solver::SolverParams;
fn main() {
    let a: Vec<u64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (from, count) = (a[0], a[1]);
    let (mut models, mut folded_models, mut edges, mut total_edges) = (0, 0, 0usize, 0usize);
    let mut lens = Vec::new();
    let mut areas = Vec::new();
    let mut roles = std::collections::BTreeMap::new();
    for s in from..from + count {
        let c = character(s);
        let Ok(rec) = reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock)
        else {
            continue;
        };
        let Ok((solver, _)) = settle_depth(rec.model, SolverParams::default(), &NoClock) else {
            continue;
        };
        let m = solver.posed_model();
        models += 1;
        let d = dihedral_angles(&m.positions, &m.faces);
        total_edges += d.len();
        let mut any = false;
        for (x, y, ang) in d {
            if ang > 150.0 {
                any = true;
                edges += 1;
                lens.push(
                    (m.positions[x as usize] - m.positions[y as usize])
                        .truncate()
                        .length(),
                );
                for f in m.faces.iter().filter(|f| f.contains(&x) && f.contains(&y)) {
                    let [p, q, r] = f.map(|i| m.positions[i as usize].truncate());
                    areas.push(0.5 * ((q - p).perp_dot(r - p)).abs());
                }
                let k = |v: u32| format!("{:?}", m.vertex_role[v as usize]);
                let mut key = [k(x), k(y)];
                key.sort();
                *roles.entry(key.join("-")).or_insert(0) += 1;
            }
        }
        if any {
            folded_models += 1;
        }
    }
    lens.sort_by(f64::total_cmp);
    areas.sort_by(f64::total_cmp);
    let q = |v: &Vec<f64>, f: f64| v[((v.len() as f64 - 1.0) * f) as usize];
    println!("{models} settled; {folded_models} with an edge >150; {edges} such edges of {total_edges}; edge xy length px median {:.2} p90 {:.2} max {:.2}; face xy area px2 median {:.2} p90 {:.2} max {:.2}; by roles {roles:?}", q(&lens,0.5), q(&lens,0.9), q(&lens,1.0), q(&areas,0.5), q(&areas,0.9), q(&areas,1.0));
}
