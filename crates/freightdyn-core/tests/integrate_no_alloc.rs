//! The integrators allocate nothing per step: a counting global allocator (per thread) sees the
//! same number of allocations for a run of 10 steps and of 100 000 steps (small fixed-size and heap-array paths,
//! with and without located events).

use freightdyn_core::integrate::{Discard, FixedStep, Integrator, Method, SwitchedSystem};
use freightdyn_core::testsystems::oscillator::{Case, FrictionModel, DIM};
use freightdyn_core::testsystems::wheelset::BenchWheelset;
use freightdyn_core::CancelToken;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the tests of this file run in parallel threads).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards to the system allocator unchanged and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller upholds `alloc`'s contract, which we pass on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A twelve-state system (heap work arrays): three uncoupled copies of a forced oscillator with
/// a slider each, as the oscillator test system provides, stacked.
#[derive(Clone)]
struct Stacked([freightdyn_core::testsystems::oscillator::ForcedOscillator; 3]);

impl SwitchedSystem for Stacked {
    fn dim(&self) -> usize {
        3 * DIM
    }
    fn event_count(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) {
        for (i, o) in self.0.iter().enumerate() {
            o.rhs(
                t,
                &y[i * DIM..(i + 1) * DIM],
                &mut d[i * DIM..(i + 1) * DIM],
            );
        }
    }
    fn events(&self, t: f64, y: &[f64], g: &mut [f64]) {
        for (i, o) in self.0.iter().enumerate() {
            o.events(t, &y[i * DIM..(i + 1) * DIM], &mut g[i..i + 1]);
        }
    }
    fn on_event(&mut self, index: usize, t: f64, y: &mut [f64]) {
        self.0[index].on_event(0, t, &mut y[index * DIM..(index + 1) * DIM]);
    }
    fn end_step(&mut self, t: f64, y: &mut [f64], inspect: bool) {
        for (i, o) in self.0.iter_mut().enumerate() {
            o.end_step(t, &mut y[i * DIM..(i + 1) * DIM], inspect);
        }
    }
}

fn allocations_of_run<S: SwitchedSystem + Clone>(
    system: &S,
    method: Method,
    h: f64,
    steps: usize,
) -> usize {
    let mut integrator =
        Integrator::new(FixedStep::new(method, h).expect("valid"), system).expect("stable");
    let mut sys = system.clone();
    let mut y = vec![0.0; system.dim()];
    let cancel = CancelToken::new();
    let before = allocations();
    let stats = integrator
        .run(&mut sys, 0.0, &mut y, steps, &cancel, &mut Discard)
        .expect("runs");
    let after = allocations();
    assert_eq!(stats.steps, steps);
    if steps > 1000 && method.locates_events() {
        assert!(
            stats.events > 10,
            "the run switches ({} events)",
            stats.events
        );
    }
    after - before
}

#[test]
fn heap_path_and_simultaneous_events_match_the_single_system() {
    // Three identical copies switch at the same instants; each copy must follow the single
    // system exactly (the heap path computes the same operations as the stack path).
    let osc = Case::new(FrictionModel::Slider, 0.4, 0.5)
        .oscillator()
        .expect("valid");
    let h = 2.0 * std::f64::consts::PI / 0.4 / 400.0;
    for method in [Method::Rk4Events, Method::Rk4] {
        let settings = FixedStep::new(method, h).expect("valid");
        let mut single = osc;
        let mut y1 = vec![0.0; DIM];
        let s1 = Integrator::new(settings, &single)
            .expect("stable")
            .run(
                &mut single,
                0.0,
                &mut y1,
                4000,
                &CancelToken::new(),
                &mut Discard,
            )
            .expect("runs");
        let mut stacked = Stacked([osc; 3]);
        let mut y3 = vec![0.0; 3 * DIM];
        let s3 = Integrator::new(settings, &stacked)
            .expect("stable")
            .run(
                &mut stacked,
                0.0,
                &mut y3,
                4000,
                &CancelToken::new(),
                &mut Discard,
            )
            .expect("runs");
        assert_eq!(s3.events, 3 * s1.events, "{method:?}");
        for block in y3.chunks(DIM) {
            assert_eq!(block, &y1[..], "{method:?}");
        }
    }
}

#[test]
fn no_allocation_per_step() {
    let osc = Case::new(FrictionModel::Slider, 1.5, 0.5)
        .oscillator()
        .expect("valid");
    let h = 2.0 * std::f64::consts::PI / 1.5 / 200.0;
    let stacked = Stacked([osc; 3]);
    let wheelset = BenchWheelset::default();
    for method in [Method::Rk4, Method::Rk4Events, Method::SemiImplicitEuler] {
        let short = allocations_of_run(&osc, method, h, 10);
        let long = allocations_of_run(&osc, method, h, 100_000);
        assert_eq!(short, long, "oscillator, {method:?}");
        let short = allocations_of_run(&wheelset, method, 2e-4, 10);
        let long = allocations_of_run(&wheelset, method, 2e-4, 100_000);
        assert_eq!(short, long, "wheelset, {method:?}");
        if method != Method::SemiImplicitEuler {
            let short = allocations_of_run(&stacked, method, h, 10);
            let long = allocations_of_run(&stacked, method, h, 100_000);
            assert_eq!(short, long, "12-state system, {method:?}");
        }
    }
}

/// A compiled vehicle as the simulator runs it (issue 15): the L&N hopper's 9 DOF model with its
/// Jenkins sliders and tabulated wheel/rail geometry (the one-product path), and the 5 DOF half
/// car with rigid sliders (holding forces, located events): no allocation per step either.
#[test]
fn model_system_allocates_nothing_per_step() {
    use freightdyn_core::analysis::simulate::ModelSystem;
    use freightdyn_core::model::vehicles::vehicle;
    use freightdyn_core::model::Element;
    let run = |model: &freightdyn_core::model::compile::CompiledModel, method: Method, steps| {
        let mut sys = ModelSystem::new(model, 20.0, Vec::new()).expect("system");
        let mut y = vec![0.0; sys.dim()];
        let dof = model
            .dof_names
            .iter()
            .position(|d| d == "front_truck.lateral" || d == "truck.lateral")
            .expect("truck");
        y[dof] = 3e-3;
        let mut integrator =
            Integrator::new(FixedStep::new(method, 1e-4).expect("valid"), &sys).expect("sizes");
        let cancel = CancelToken::new();
        let before = allocations();
        integrator
            .run(&mut sys, 0.0, &mut y, steps, &cancel, &mut Discard)
            .expect("runs");
        allocations() - before
    };
    let nine = vehicle("ln-hopper", 6, "9dof")
        .and_then(|m| m.compile())
        .expect("model");
    let mut half = vehicle("ln-hopper", 6, "5dof").expect("model");
    for e in &mut half.elements {
        if let Element::CoulombFriction {
            stick_stiffness, ..
        } = e
        {
            *stick_stiffness = None;
        }
    }
    let half = half.compile().expect("model");
    for method in [Method::Rk4, Method::Rk4Events, Method::SemiImplicitEuler] {
        assert_eq!(
            run(&nine, method, 10),
            run(&nine, method, 2000),
            "9 DOF, {method:?}"
        );
        assert_eq!(
            run(&half, method, 10),
            run(&half, method, 2000),
            "5 DOF rigid, {method:?}"
        );
    }
}
