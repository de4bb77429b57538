//! Co-simulate WingRockPlant.fmu and WingRockController.fmu with the `fmi` crate (a Rust master).
//!
//!     cargo run --release -p fmu-build                 # builds dist/*.fmu
//!     cargo run --release -p fmu-build --example fmi_closed_loop   # this file (FMUs from $WINGROCK_DIST or dist/)
//!
//! Gauss–Seidel at 1 ms for 20 s, the paper's large case at α = 25 deg; prints every second.

use fmi::{
    fmi2::{
        import::Fmi2Import,
        instance::{CoSimulation, Common, InstanceCS},
    },
    traits::{FmiImport, FmiInstance},
};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Value reference of the variable `name`.
fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import.model_description().model_variable_by_name(name).expect("known variable").value_reference
}

/// Imports `<dist>/<id>.fmu` (`$WINGROCK_DIST`, default `dist`), sets `start` values by name and
/// initializes.
fn load(id: &str, start: &[(&str, f64)]) -> Result<(Fmi2Import, InstanceCS)> {
    let dist = std::env::var("WINGROCK_DIST").unwrap_or_else(|_| "dist".into());
    let path = std::path::Path::new(&dist).join(format!("{id}.fmu"));
    let import: Fmi2Import = fmi::import::from_path(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut inst = import.instantiate_cs(id, false, true)?;
    let (names, values): (Vec<_>, Vec<_>) = start.iter().map(|(n, v)| (vr(&import, n), *v)).unzip();
    inst.set_real(&names, &values)?;
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None)?;
    FmiInstance::exit_initialization_mode(&mut inst)?;
    Ok((import, inst))
}

fn main() -> Result<()> {
    let (pi, mut plant) = load("WingRockPlant", &[("alpha", 25.0), ("phi0", 1.8), ("p0", 1.0)])?;
    let (ci, mut ctrl) = load("WingRockController", &[("gamma_pi", 0.3)])?;
    let (pv, cv) = (|n| vr(&pi, n), |n| vr(&ci, n));
    let (state, c_in, c_out, u) = ([pv("phi"), pv("p")], [cv("phi"), cv("p")], [cv("u"), cv("e1")], [pv("u")]);
    let (h, mut t) = (1e-3, 0.0);
    let (mut x, mut y) = ([0.0; 2], [0.0; 2]);
    for k in 0..=20_000 {
        plant.get_real(&state, &mut x)?; // plant outputs at t
        ctrl.set_real(&c_in, &x)?; // → controller inputs
        ctrl.get_real(&c_out, &mut y)?; // u at the same t (direct feedthrough)
        plant.set_real(&u, &y[..1])?;
        if k % 1000 == 0 {
            println!("t = {t:5.2} s  phi = {:+.5} rad  e1 = {:+.2e} rad  u = {:+9.3} rad/s2", x[0], y[1], y[0]);
        }
        if k < 20_000 {
            ctrl.do_step(t, h, true)?;
            plant.do_step(t, h, true)?;
            t += h;
        }
    }
    Common::terminate(&mut ctrl)?;
    Common::terminate(&mut plant)?;
    Ok(())
}
