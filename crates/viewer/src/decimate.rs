//! Which samples go into the page: a long run keeps every k-th sample (and always the last), so
//! the page holds at most [`MAX_FRAMES`] frames and stays small enough to open quickly.

/// The most frames a page holds.
pub const MAX_FRAMES: usize = 2000;

/// Indices of the kept samples out of `n`: all when they fit, else every
/// `ceil(n / (max_frames - 1))`-th from the first, plus the last, so playback spans the run.
pub fn kept_samples(n: usize, max_frames: usize) -> Vec<usize> {
    if n <= max_frames {
        return (0..n).collect();
    }
    // One frame is reserved for the last sample.
    let stride = n.div_ceil(max_frames.saturating_sub(1).max(1));
    let mut kept: Vec<usize> = (0..n).step_by(stride.max(1)).collect();
    if kept.last() != Some(&(n - 1)) {
        kept.push(n - 1);
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_runs_keep_every_sample() {
        assert_eq!(kept_samples(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(kept_samples(1, 10), vec![0]);
        assert!(kept_samples(0, 10).is_empty());
        assert_eq!(kept_samples(MAX_FRAMES, MAX_FRAMES).len(), MAX_FRAMES);
    }

    #[test]
    fn long_runs_stay_under_the_cap_and_keep_both_ends() {
        for n in [2000, 2001, 4999, 100_000, 123_457] {
            let k = kept_samples(n, MAX_FRAMES);
            assert!(k.len() <= MAX_FRAMES, "n = {n}: {} frames", k.len());
            assert_eq!(k[0], 0);
            assert_eq!(*k.last().unwrap(), n - 1);
            assert!(k.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
