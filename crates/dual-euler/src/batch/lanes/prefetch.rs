//! Prefetching: the next block's inputs and outputs fetched into the cache in parts while this
//! block computes.

use super::BLOCK;
use crate::batch::dispatch::prefetch_at;

/// The memory of the next block (its inputs and outputs), fetched into the cache in parts while
/// this block computes. The hardware prefetcher sees no access to these arrays while a block
/// computes, so without this the next block's transposition and stores wait for memory: 1e6 ZXZ
/// matrices (AVX-512) took 31 ms against 18 ns per matrix in the cache. Fetching the whole next
/// block at the start of each block saved only 5% (the requests queue behind the core's few
/// line-fill buffers); spread over the `atan2` loops, as here, the kernel took 22 ms (18 ms since
/// its block arrays are allocated once per call; BENCHMARKS.md, "The bulk path").
pub(super) struct Ahead {
    /// Per span (input, outputs): the start of its first cache line, how many lines it
    /// touches, and the lines per part (rounded up: the last parts may have fewer or none).
    spans: [Span; 2],
}

#[derive(Clone, Copy)]
struct Span {
    first_line: *const u8,
    lines: usize,
    per_part: usize,
}

impl Ahead {
    const LINE: usize = 64;

    /// Nothing to fetch.
    pub(super) const NONE: Ahead = Ahead {
        spans: [Span {
            first_line: core::ptr::null(),
            lines: 0,
            per_part: 0,
        }; 2],
    };

    /// Block `b + 1` of `input` and `out`, in `parts` parts: every line those items touch,
    /// none past them.
    pub(super) fn new<A, B>(input: &[A], out: &[B], b: usize, parts: usize) -> Self {
        let span = |start: *const u8, bytes: usize| {
            let skew = start.addr() % Self::LINE;
            let lines = if bytes == 0 {
                0
            } else {
                (skew + bytes).div_ceil(Self::LINE)
            };
            Span {
                first_line: start.wrapping_sub(skew),
                lines,
                per_part: lines.div_ceil(parts.max(1)),
            }
        };
        let next = |len: usize| {
            let start = ((b + 1) * BLOCK).min(len);
            start..(start + BLOCK).min(len)
        };
        let (i, o) = (next(input.len()), next(out.len()));
        Ahead {
            spans: [
                span(input[i.start..].as_ptr().cast(), size_of_val(&input[i])),
                span(out[o.start..].as_ptr().cast(), size_of_val(&out[o])),
            ],
        }
    }

    /// Fetches part `c` of every span.
    #[inline(always)]
    pub(super) fn part(&self, c: usize) {
        for span in &self.spans {
            for line in span.part(c) {
                prefetch_at(span.first_line.wrapping_add(line * Self::LINE));
            }
        }
    }
}

impl Span {
    /// The lines of part `c`.
    #[inline(always)]
    fn part(&self, c: usize) -> core::ops::Range<usize> {
        let from = c * self.per_part;
        from..(from + self.per_part).min(self.lines).max(from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parts of every span cover exactly the lines of the next block's items, in order.
    fn covers<A>(items: &[A], b: usize, parts: usize) {
        let ahead = Ahead::new(items, items, b, parts);
        let span = ahead.spans[0];
        let mut next = 0;
        for c in 0..parts {
            let r = span.part(c);
            if !r.is_empty() {
                assert_eq!(r.start, next, "{b} {parts} {c}");
                next = r.end;
            }
        }
        assert_eq!(next, span.lines);
        let start = ((b + 1) * BLOCK).min(items.len());
        let end = (start + BLOCK).min(items.len());
        if start < end {
            let first = items[start..].as_ptr().addr();
            let last = items[..end].as_ptr_range().end.addr() - 1;
            assert_eq!(span.first_line.addr(), first - first % Ahead::LINE);
            assert_eq!(span.lines, last / Ahead::LINE - first / Ahead::LINE + 1);
        } else {
            assert_eq!(span.lines, 0);
        }
    }

    #[test]
    fn the_parts_cover_the_next_block() {
        for len in [0, 1, 11, 63, 64, 65, 100, 128, 200, 1000] {
            let m64 = vec![[0.0f64; 9]; len];
            let m32 = vec![[0.0f32; 9]; len];
            let q64 = vec![[0.0f64; 4]; len];
            let o64 = vec![[[0.0f64; 3]; 2]; len];
            for b in 0..len.div_ceil(BLOCK) + 1 {
                for parts in [24, 48, 12, 7] {
                    covers(&m64, b, parts);
                    covers(&m32, b, parts);
                    covers(&q64, b, parts);
                    covers(&o64, b, parts);
                    // An odd offset: spans that do not start on a line.
                    covers(&m64[len.min(1)..], b, parts);
                }
            }
        }
    }
}
