//! The thread-safety contract (docs/reliability.md), bounded to a few seconds: distinct instances
//! of both models and both FMI versions on several threads give the results of one thread bit for
//! bit, while another thread instantiates and frees instances and calls the freed handles.

use std::sync::atomic::{AtomicBool, Ordering};

use fmi_layer::abi;
use fmi_layer::ffi::fmi2Component;
use fmi_layer_testing::{vr, Fmu, CS, ERROR, OK};
use wingrock_fmus::{ControllerFmu as C, PlantFmu as P};

use super::round4::{run2, run3, Extra};

const THREADS: usize = 4;

/// The four runs of one thread: controller and plant, FMI 2.0 and FMI 3.0, with gets.
fn runs() -> [Vec<u64>; 4] {
    [
        run2::<C>(&["phi", "p"], "u", false, Extra::Gets),
        run3::<C>(&["phi", "p"], "u", false, Extra::Gets),
        run2::<P>(&["u"], "phi", false, Extra::Gets),
        run3::<P>(&["u"], "phi", false, Extra::Gets),
    ]
}

#[test]
fn threads_on_distinct_instances_equal_one_thread_amid_free_and_instantiate_churn() {
    let alone = runs();
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let churn = s.spawn(|| {
            let mut stale: Vec<usize> = Vec::new();
            let mut rounds = 0;
            while !stop.load(Ordering::Relaxed) || rounds < 100 {
                let f = Fmu::<C>::started(CS, false, 0.0, &[]);
                assert_eq!(f.step(0.0, 0.01), OK);
                stale.push(f.c as usize);
                drop(f);
                for &c in stale.iter().rev().take(8) {
                    let mut v = 0.0;
                    let c = c as fmi2Component;
                    assert_eq!(unsafe { abi::get_real::<C>(c, &vr::<C>("u"), 1, &mut v) }, ERROR);
                    assert_eq!(unsafe { abi::do_step::<C>(c, 0.01, 0.01, 0) }, ERROR);
                }
                rounds += 1;
            }
            rounds
        });
        let workers: Vec<_> = (0..THREADS).map(|_| s.spawn(runs)).collect();
        for w in workers {
            assert!(w.join().unwrap() == alone, "a thread's results differ from one thread's");
        }
        stop.store(true, Ordering::Relaxed);
        assert!(churn.join().unwrap() >= 100);
    });
}
