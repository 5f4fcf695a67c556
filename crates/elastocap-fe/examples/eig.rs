use elastocap_fe::assembly::{HessianPattern, Order};
use elastocap_fe::initial_guess::spherical_cap;
use elastocap_fe::mesh::Layout;
use elastocap_fe::problem::Problem;
use elastocap_model::Scene;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = Scene::from_toml_str(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    let layout = Layout::from_total(40);
    let (mesh, u, p) = spherical_cap(&scene, layout, None).unwrap();
    let pr = Problem::new(&scene);
    let pat = HessianPattern::new(&mesh);
    let e = pr.energy(&mesh, &u, &pat, Order::Full);
    let v = pr.liquid_volume(&mesh, &u, &pat, Order::Full);
    let n = pat.n;
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    for c in 0..n {
        for idx in pat.col_ptr[c]..pat.col_ptr[c + 1] {
            let r = pat.row_idx[idx];
            let val = e.hess[idx] - p * v.hess[idx];
            m[(r, c)] = val;
            m[(c, r)] = val;
        }
    }
    let eig = m.clone().symmetric_eigen();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|a, b| {
        eig.eigenvalues[*a]
            .partial_cmp(&eig.eigenvalues[*b])
            .unwrap()
    });
    println!("layout {:?} n={n} p={p}", layout);
    for &k in idx.iter().take(6) {
        let vec = eig.eigenvectors.column(k);
        let mut comp: Vec<(usize, f64)> = vec.iter().enumerate().map(|(i, x)| (i, *x)).collect();
        comp.sort_by(|a, b| b.1.abs().partial_cmp(&a.1.abs()).unwrap());
        println!(
            "eig {:.4e}: top dofs {:?}",
            eig.eigenvalues[k],
            &comp[..5]
                .iter()
                .map(|(i, x)| format!("{i}:{x:.2}"))
                .collect::<Vec<_>>()
        );
    }
    println!(
        "r_t={} z_t={} zc={} A={}",
        layout.r_t(),
        layout.z_t(),
        layout.z_centre(),
        layout.contact_reference()
    );
}
