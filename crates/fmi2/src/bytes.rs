//! The byte reader of serialized FMU states: little-endian fields read in order from a byte
//! slice, where running past the end is a [`Truncated`] error (which each model words in its
//! own message) and never a panic.

/// A read ran past the end: it wanted bytes at `at`, the state has `len`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Truncated {
    /// The position of the read (bytes from the start).
    pub at: usize,
    /// The length of the serialized state (bytes).
    pub len: usize,
}

/// Reads a serialized state from the start.
#[derive(Debug, Clone)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader at byte 0 of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, at: 0 }
    }

    /// The position (bytes read so far).
    pub fn at(&self) -> usize {
        self.at
    }

    /// The bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    /// The next `n` bytes; past the end nothing is read.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], Truncated> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or(Truncated {
                at: self.at,
                len: self.bytes.len(),
            })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    /// The next `N` bytes as an array.
    pub fn array<const N: usize>(&mut self) -> Result<[u8; N], Truncated> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_in_order_and_a_read_past_the_end_reads_nothing() {
        let mut r = Reader::new(&[1, 2, 3, 4, 5]);
        assert_eq!(r.take(1), Ok(&[1u8][..]));
        assert_eq!(r.array::<2>(), Ok([2, 3]));
        assert_eq!(r.take(3), Err(Truncated { at: 3, len: 5 }));
        assert_eq!(r.take(usize::MAX), Err(Truncated { at: 3, len: 5 }));
        assert_eq!((r.at(), r.remaining()), (3, 2));
        assert_eq!(r.array::<2>(), Ok([4, 5]));
        assert_eq!(r.remaining(), 0);
    }
}
