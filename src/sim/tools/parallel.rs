//! Independent pieces of work over many items: on all cores natively (rayon), one after
//! the other in the browser (one thread there). Each result is its item's own, so what is
//! computed does not depend on the number of threads or the order in which they finish.

/// Whether the work runs on all cores (natively) or on one thread (the browser).
pub const ON_ALL_CORES: bool = cfg!(not(target_arch = "wasm32"));

/// `f` of every item, in the items' order.
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        items.par_iter().map(f).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        items.iter().map(f).collect()
    }
}

/// `f` on every item, each changed on its own.
pub fn for_each<T: Send>(items: &mut [T], f: impl Fn(&mut T) + Sync + Send) {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        items.par_iter_mut().for_each(f);
    }
    #[cfg(target_arch = "wasm32")]
    {
        items.iter_mut().for_each(f);
    }
}

/// The threads the work runs on: those of the rayon pool it is called in natively, one
/// in the browser.
pub fn threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    {
        rayon::current_num_threads()
    }
    #[cfg(target_arch = "wasm32")]
    {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_items_order_whatever_the_threads() {
        let items: Vec<u64> = (0..1000).collect();
        let squares = map(&items, |i| i * i);
        assert_eq!(squares, items.iter().map(|i| i * i).collect::<Vec<_>>());
        let mut changed = items.clone();
        for_each(&mut changed, |i| *i += 1);
        assert!(changed.iter().zip(&items).all(|(a, b)| *a == b + 1));
        assert!(threads() >= 1);
    }
}
