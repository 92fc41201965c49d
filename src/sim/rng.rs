use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The random stream of one consumer: keyed by the run's seed, and by the consumer's name as
/// ChaCha's stream number, so adding a consumer never shifts the numbers another one draws.
pub fn stream(seed: u64, name: &str) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(fnv1a(name.as_bytes()));
    rng
}

/// FNV-1a: stable across platforms and Rust versions, unlike `DefaultHasher`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn streams_differ_by_name_and_repeat_by_seed() {
        let a: u64 = stream(7, "laser").random();
        let b: u64 = stream(7, "odometry").random();
        let c: u64 = stream(7, "laser").random();
        let d: u64 = stream(8, "laser").random();
        assert_ne!(a, b);
        assert_eq!(a, c);
        assert_ne!(a, d);
    }
}
