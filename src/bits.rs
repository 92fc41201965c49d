//! Bits written and read most significant first: what the packed stores (the skeleton's chain
//! codes, a dropped window's states) are made of.

pub(crate) struct BitWriter {
    bytes: Vec<u8>,
    bits: usize,
}

impl BitWriter {
    pub(crate) fn new() -> Self {
        Self {
            bytes: Vec::new(),
            bits: 0,
        }
    }

    /// The low `width` bits of `value`.
    pub(crate) fn put(&mut self, value: u32, width: u32) {
        for i in (0..width).rev() {
            if self.bits.is_multiple_of(8) {
                self.bytes.push(0);
            }
            if value >> i & 1 == 1 {
                let last = self.bytes.len() - 1;
                self.bytes[last] |= 0x80 >> (self.bits % 8);
            }
            self.bits += 1;
        }
    }

    /// `value` ≥ 1 in Elias gamma code: as many zeros as it has bits after the first, then its
    /// bits (1 bit for 1, 3 for 2-3, 5 for 4-7, ...).
    pub(crate) fn put_gamma(&mut self, value: u32) {
        debug_assert!(value >= 1);
        let width = u32::BITS - value.leading_zeros();
        self.put(0, width - 1);
        self.put(value, width);
    }

    pub(crate) fn finish(self) -> Box<[u8]> {
        self.bytes.into_boxed_slice()
    }
}

pub(crate) struct BitReader<'a> {
    bytes: &'a [u8],
    bit: usize,
}

impl<'a> BitReader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, bit: 0 }
    }

    /// The next `width` bits; past the end they read as zeros.
    pub(crate) fn get(&mut self, width: u32) -> u32 {
        let mut value = 0;
        for _ in 0..width {
            let byte = self.bytes.get(self.bit / 8).copied().unwrap_or(0);
            value = value << 1 | u32::from(byte >> (7 - self.bit % 8) & 1);
            self.bit += 1;
        }
        value
    }

    pub(crate) fn get_gamma(&mut self) -> u32 {
        // At most 31 zeros: a cut or corrupt code past its end reads zeros, and a value's
        // first bit must still fit.
        let mut zeros = 0;
        while zeros < u32::BITS - 1 && self.get(1) == 0 {
            zeros += 1;
        }
        (1 << zeros) | self.get(zeros)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_widths_and_gamma_codes_read_back() {
        let mut out = BitWriter::new();
        out.put(0b101, 3);
        for v in [1, 2, 3, 4, 7, 8, 100, 65_535] {
            out.put_gamma(v);
        }
        out.put(0xAB, 8);
        let code = out.finish();
        // 3 + (1 + 3 + 3 + 5 + 5 + 7 + 13 + 31) + 8 bits.
        assert_eq!(code.len(), 79_usize.div_ceil(8));
        let mut input = BitReader::new(&code);
        assert_eq!(input.get(3), 0b101);
        for v in [1, 2, 3, 4, 7, 8, 100, 65_535] {
            assert_eq!(input.get_gamma(), v);
        }
        assert_eq!(input.get(8), 0xAB);
    }
}
