//! Checkpoint state: a plain little-endian byte record that each part of a run (the time
//! loop, vehicles, controllers, outputs) appends its state to and reads it back from in
//! the same order. Floating-point values are stored as their bit patterns, so a restored
//! run continues bit for bit.

/// Appends values to a state record.
#[derive(Debug, Default)]
pub struct StateWriter {
    /// The record so far.
    pub bytes: Vec<u8>,
}

impl StateWriter {
    /// Clears the record, keeping its allocation.
    pub fn clear(&mut self) {
        self.bytes.clear();
    }

    /// Appends a count or index.
    pub fn usize(&mut self, x: usize) {
        self.bytes.extend_from_slice(&(x as u64).to_le_bytes());
    }

    /// Appends a number (its exact bits).
    pub fn f64(&mut self, x: f64) {
        self.bytes.extend_from_slice(&x.to_bits().to_le_bytes());
    }

    /// Appends a flag.
    pub fn bool(&mut self, x: bool) {
        self.bytes.push(x as u8);
    }

    /// Appends a length-prefixed list of numbers.
    pub fn f64s(&mut self, x: &[f64]) {
        self.usize(x.len());
        for &v in x {
            self.f64(v);
        }
    }

    /// Appends a length-prefixed UTF-8 string.
    pub fn str(&mut self, x: &str) {
        self.usize(x.len());
        self.bytes.extend_from_slice(x.as_bytes());
    }
}

/// Reads values back from a state record, in the order they were written.
#[derive(Debug)]
pub struct StateReader<'a> {
    rest: &'a [u8],
}

impl<'a> StateReader<'a> {
    /// Reads from the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { rest: bytes }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.rest.len() < n {
            return Err("the checkpoint is truncated".into());
        }
        let (a, b) = self.rest.split_at(n);
        self.rest = b;
        Ok(a)
    }

    /// Reads a count or index.
    pub fn usize(&mut self) -> Result<usize, String> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize)
    }

    /// Reads a number.
    pub fn f64(&mut self) -> Result<f64, String> {
        let b = self.take(8)?;
        Ok(f64::from_bits(u64::from_le_bytes(
            b.try_into().expect("8 bytes"),
        )))
    }

    /// Reads a flag.
    pub fn bool(&mut self) -> Result<bool, String> {
        Ok(self.take(1)?[0] != 0)
    }

    /// Reads a list of numbers into `out`, whose length must match the stored one.
    pub fn f64s_into(&mut self, out: &mut [f64]) -> Result<(), String> {
        let n = self.usize()?;
        if n != out.len() {
            return Err(format!(
                "the checkpoint holds {n} values where the model has {}: not from this deck",
                out.len()
            ));
        }
        for o in out {
            *o = self.f64()?;
        }
        Ok(())
    }

    /// Reads a list of numbers.
    pub fn f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.usize()?;
        if n > self.rest.len() / 8 {
            return Err("the checkpoint is truncated".into());
        }
        (0..n).map(|_| self.f64()).collect()
    }

    /// Reads a string.
    pub fn str(&mut self) -> Result<String, String> {
        let n = self.usize()?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|e| e.to_string())
    }

    /// Whether everything was read.
    pub fn is_empty(&self) -> bool {
        self.rest.is_empty()
    }
}

/// A part of a run whose state can be checkpointed and restored.
pub trait Snapshot {
    /// Appends the state; an error when this part cannot be checkpointed.
    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String>;
    /// Restores the state written by [`Snapshot::save_state`].
    fn restore_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_come_back_bit_for_bit() {
        let mut w = StateWriter::default();
        let xs = [0.1, -0.0, f64::MIN_POSITIVE, 1e300, f64::NAN];
        w.usize(7);
        w.f64s(&xs);
        w.bool(true);
        w.str("name ü");
        let mut r = StateReader::new(&w.bytes);
        assert_eq!(r.usize().unwrap(), 7);
        let back = r.f64s().unwrap();
        assert!(xs
            .iter()
            .zip(&back)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(r.bool().unwrap());
        assert_eq!(r.str().unwrap(), "name ü");
        assert!(r.is_empty());
        assert!(r.usize().is_err(), "reading past the end is an error");
        let mut short = StateReader::new(&w.bytes[..12]);
        short.usize().unwrap();
        assert!(short.f64s().is_err());
    }
}
