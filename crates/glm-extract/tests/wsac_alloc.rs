//! WSAC and WSAC-GE allocate nothing per scan once warmed up (issue 5): a counting
//! global allocator in its own test binary.
use glm_extract::{Extractor, LineMap, Scan, ScanGeometry, Wsac, WsacGe};
use glm_fit::rng_from_seed;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn scans() -> Vec<Scan> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let g = ScanGeometry {
        angle_min: b.laser.angle_min,
        angle_increment: b.laser.resolution,
        range_min: 0.0,
        range_max: b.laser.max_range,
    };
    sim.scans
        .iter()
        .step_by(35)
        .map(|s| Scan::new(g, s.ranges.clone()).unwrap())
        .collect()
}

#[test]
fn no_allocation_per_scan_once_warmed() {
    let scans = scans();
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::default()),
        Box::new(WsacGe::default()),
        Box::new(WsacGe::window_ablation()),
    ];
    for ex in &exs {
        let mut map = LineMap::new();
        let mut rng = rng_from_seed(3);
        // Warm up: every scan once (buffers grow to their largest size).
        for _ in 0..2 {
            for s in &scans {
                ex.extract_into(s, &mut rng, &mut map);
            }
        }
        let mut rng = rng_from_seed(3);
        let before = ALLOCS.load(Ordering::Relaxed);
        let mut lines = 0;
        for s in &scans {
            ex.extract_into(s, &mut rng, &mut map);
            lines += map.len();
        }
        let after = ALLOCS.load(Ordering::Relaxed);
        assert!(lines > 0, "{}", ex.name());
        assert_eq!(
            after - before,
            0,
            "{}: {} allocations",
            ex.name(),
            after - before
        );
    }
}
