//! Independent episodes in parallel, consumed in order.
//!
//! Episodes are computed in chunks on the rayon pool and handed to the
//! consumer in index order, so files and results do not depend on the number
//! of threads (every episode draws only from its own streams).

use rayon::prelude::*;

/// Computes `work(i)` for `i` in `range` in parallel and feeds the results to
/// `consume` in index order; stops at the first error of either.
pub fn ordered_par_map<T, E, W, C>(range: std::ops::Range<u64>, work: W, mut consume: C) -> Result<(), E>
where
    T: Send,
    E: Send,
    W: Fn(u64) -> Result<T, E> + Sync,
    C: FnMut(u64, T) -> Result<(), E>,
{
    let chunk = (rayon::current_num_threads() as u64 * 4).max(1);
    let mut start = range.start;
    while start < range.end {
        let end = (start + chunk).min(range.end);
        let results: Vec<Result<T, E>> = (start..end).into_par_iter().map(&work).collect();
        for (i, r) in (start..end).zip(results) {
            consume(i, r?)?;
        }
        start = end;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_arrive_in_order() {
        let mut seen = Vec::new();
        ordered_par_map::<u64, (), _, _>(
            3..40,
            |i| Ok(i * i),
            |i, v| {
                seen.push((i, v));
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(seen, (3..40).map(|i| (i, i * i)).collect::<Vec<_>>());
    }
}
