//! Independent pieces of one computation shared between the machine's cores, with results in
//! input order — so what is computed never depends on how many threads there were.
//!
//! Why here and not a crate: the core needs one operation (an ordered map over a few costly,
//! unequal items, such as the parts of a character), `std::thread::scope` does it in a few
//! lines, and a thread pool crate would add build time for every target while the browser
//! cannot use it (`wasm32-unknown-unknown` has no threads: there the map runs in order on the
//! calling thread, and the page spreads work over its workers instead).

/// Most threads one map uses: the items are a character's parts (a handful), and on the
/// machines this runs on more threads than cores only add switching.
pub const MAX_THREADS: usize = 4;

/// `f` applied to every item, results in the order of `items`.
///
/// `cost` estimates each item's work (any unit): the costliest items are started first, so
/// a long item does not start last and leave the other threads idle. Items whose total cost is
/// under `worth_threads` run in order on the calling thread (starting a thread takes tens of
/// µs). Where threads cannot be started the calling thread does everything; a panic in `f`
/// reaches the caller (where several items panic, which one's payload arrives may differ from
/// the in-order run).
pub fn ordered_map<T, R, F>(
    items: &[T],
    cost: impl Fn(&T) -> f64,
    worth_threads: f64,
    f: F,
) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    let threads = threads().min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let costs: Vec<f64> = items.iter().map(cost).collect();
    if costs.iter().sum::<f64>() < worth_threads {
        return items.iter().map(f).collect();
    }
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    shared_map(items, &order, threads, &f)
}

/// `a()` and `b()`, `a` on a helper thread where `worth_threads` and threads can be started
/// (otherwise both in order here). A panic in either reaches the caller.
pub fn join<A, B>(
    worth_threads: bool,
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B,
) -> (A, B)
where
    A: Send,
{
    if !worth_threads || threads() < 2 {
        return (a(), b());
    }
    helper_join(a, b)
}

#[cfg(target_arch = "wasm32")]
fn helper_join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

#[cfg(not(target_arch = "wasm32"))]
fn helper_join<A: Send, B>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B) -> (A, B) {
    use std::sync::{Mutex, PoisonError};
    // Borrowed by the helper; where no helper starts, `a` is still in it and runs here.
    let slot = Mutex::new(Some(a));
    let take = || slot.lock().unwrap_or_else(PoisonError::into_inner).take();
    std::thread::scope(|scope| {
        let helper = std::thread::Builder::new()
            .spawn_scoped(scope, || take().map(|a| a()))
            .ok();
        let rb = b();
        let ra = helper.and_then(|h| match h.join() {
            Ok(ra) => ra,
            Err(panic) => std::panic::resume_unwind(panic),
        });
        let ra = match ra {
            Some(ra) => ra,
            None => take().map(|a| a()).expect("`a` runs exactly once"),
        };
        (ra, rb)
    })
}

thread_local! {
    /// Set inside [`in_order`].
    static IN_ORDER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with every [`ordered_map`] it makes (on this thread) done in order on this thread:
/// for callers that already keep every core busy (the fuzzer's jobs), and for tests that
/// compare against the single-threaded result.
pub fn in_order<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            IN_ORDER.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(IN_ORDER.with(|c| c.replace(true)));
    f()
}

/// The most threads an [`ordered_map`] started here may use: 1 on wasm32 and inside
/// [`in_order`] (small work stays on one thread whatever this says).
pub fn threads() -> usize {
    if IN_ORDER.with(|c| c.get()) {
        1
    } else {
        available_threads()
    }
}

#[cfg(target_arch = "wasm32")]
fn available_threads() -> usize {
    1
}

#[cfg(not(target_arch = "wasm32"))]
fn available_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(MAX_THREADS)
}

#[cfg(target_arch = "wasm32")]
fn shared_map<T, R, F: Fn(&T) -> R>(items: &[T], _: &[usize], _: usize, f: &F) -> Vec<R> {
    items.iter().map(f).collect()
}

/// The calling thread and `threads − 1` helpers take items from `order` one at a time until
/// none is left.
#[cfg(not(target_arch = "wasm32"))]
fn shared_map<T, R, F>(items: &[T], order: &[usize], threads: usize, f: &F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(&i) = order.get(k) else { break };
            done.push((i, f(&items[i])));
        }
        done
    };
    let mut slots: Vec<Option<R>> = std::iter::repeat_with(|| None).take(items.len()).collect();
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads)
            .filter_map(|_| std::thread::Builder::new().spawn_scoped(scope, work).ok())
            .collect();
        let mut all = work();
        for h in helpers {
            match h.join() {
                Ok(done) => all.extend(done),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        for (i, r) in all {
            slots[i] = Some(r);
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every item is taken by exactly one thread"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn results_come_in_input_order_whatever_thread_computed_them() {
        let items: Vec<u64> = (0..37).collect();
        let calls = AtomicUsize::new(0);
        let out = ordered_map(
            &items,
            |&x| (x % 5) as f64,
            0.0,
            |&x| {
                calls.fetch_add(1, Ordering::Relaxed);
                // Unequal work, so threads finish out of order.
                (0..(x % 7) * 20_000).fold(x, |a, b| a.wrapping_mul(31).wrapping_add(b))
            },
        );
        let expected: Vec<u64> = items
            .iter()
            .map(|&x| (0..(x % 7) * 20_000).fold(x, |a, b| a.wrapping_mul(31).wrapping_add(b)))
            .collect();
        assert_eq!(out, expected);
        assert_eq!(calls.load(Ordering::Relaxed), items.len(), "each item once");
    }

    #[test]
    fn cheap_work_stays_on_the_calling_thread() {
        let me = std::thread::current().id();
        let items = [1, 2, 3];
        let on = ordered_map(&items, |_| 1.0, 100.0, |_| std::thread::current().id());
        assert!(on.iter().all(|&t| t == me));
    }

    #[test]
    fn a_panic_in_one_item_reaches_the_caller() {
        let items: Vec<u32> = (0..8).collect();
        let r = std::panic::catch_unwind(|| {
            ordered_map(
                &items,
                |_| 1.0,
                0.0,
                |&x| {
                    assert!(x != 5, "item five fails");
                    x
                },
            )
        });
        assert!(r.is_err());
    }

    #[test]
    fn in_order_keeps_the_work_on_the_calling_thread_and_ends_with_it() {
        let me = std::thread::current().id();
        let items: Vec<u32> = (0..16).collect();
        let spin = |_: &u32| {
            // Long enough that a helper thread would take some items.
            let t = (0..200_000u64).fold(0u64, |a, b| a ^ b.wrapping_mul(2654435761));
            (std::thread::current().id(), t)
        };
        let inside = in_order(|| ordered_map(&items, |_| 1.0, 0.0, spin));
        assert!(inside.iter().all(|&(t, _)| t == me));
        assert!(
            !IN_ORDER.with(|c| c.get()),
            "the setting ends with the call"
        );
    }

    #[test]
    fn join_gives_both_results_threaded_or_in_order() {
        let f = |k: u64| (0..300_000u64).fold(k, |a, b| a.wrapping_mul(6364136223846793005) ^ b);
        let expected = (f(1), f(2));
        assert_eq!(join(true, || f(1), || f(2)), expected);
        assert_eq!(join(false, || f(1), || f(2)), expected);
        assert_eq!(in_order(|| join(true, || f(1), || f(2))), expected);
        let me = std::thread::current().id();
        let (ta, tb) = in_order(|| {
            join(
                true,
                || std::thread::current().id(),
                || std::thread::current().id(),
            )
        });
        assert_eq!((ta, tb), (me, me));
    }

    #[test]
    fn no_items_give_no_results() {
        let out: Vec<u8> = ordered_map(&[] as &[u8], |_| 1.0, 0.0, |&x| x);
        assert!(out.is_empty());
    }
}
