//! Hot paths do not allocate once warmed: a counting global allocator (per thread)
//! around a third pass over the same benchmark scans.
use crate::common::*;
use glm_extract::{LineMap, extractor};
use glm_fit::rng_from_seed;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Every registered extractor — baselines, WSAC, WSAC-GE and its ablations — allocates
/// nothing on a third pass over the scans, and finds lines.
#[test]
fn extract_into_does_not_allocate_once_warmed() {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 5).unwrap();
    let scans: Vec<_> = sim
        .scans
        .iter()
        .step_by(35)
        .map(|s| from_sim(s, &b.laser))
        .collect();
    // Every registered extractor, and WSAC and WSAC-GE under the per-scan sensor model.
    let mut all: Vec<(String, Box<dyn glm_extract::Extractor>)> = glm_extract::names()
        .iter()
        .map(|&n| (n.to_string(), extractor(n).unwrap()))
        .collect();
    let mut w = glm_extract::WsacOptions::default();
    w.common.sensor = glm_extract::SensorModel::TUNED;
    all.push((
        "wsac (tuned sensor)".into(),
        Box::new(glm_extract::Wsac::new(w).unwrap()),
    ));
    let mut g = glm_extract::WsacGeOptions::default();
    g.common.sensor = glm_extract::SensorModel::TUNED;
    all.push((
        "wsac-ge (tuned sensor)".into(),
        Box::new(glm_extract::WsacGe::new(g).unwrap()),
    ));
    for (name, ex) in &all {
        let mut map = LineMap::new();
        for _ in 0..2 {
            let mut rng = rng_from_seed(4);
            for s in &scans {
                ex.extract_into(s, &mut rng, &mut map);
            }
        }
        let mut rng = rng_from_seed(4);
        let mut lines = 0;
        let before = ALLOCS.with(|c| c.get());
        for s in &scans {
            ex.extract_into(s, &mut rng, &mut map);
            lines += map.len();
        }
        let after = ALLOCS.with(|c| c.get());
        assert!(lines > 0, "{name} found no line");
        assert_eq!(
            after - before,
            0,
            "{name} allocated {} times",
            after - before
        );
    }
}
