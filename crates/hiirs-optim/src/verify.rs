//! Whole-checkpoint verification: an integrity digest over the content, the shapes of the
//! stored population, and a bit-for-bit re-evaluation of every stored design.
//!
//! A checkpoint is only trusted as a whole: a resumed run must end exactly as the
//! uninterrupted one would, so any edit (a counter, a design value, a deleted population
//! entry, the RNG state, an objective) is refused, never silently continued.

use crate::{evaluate_designs, Individual, OptimError, Problem, ProblemSignature};

/// Name of the top-level checkpoint field holding the digest.
pub const DIGEST_FIELD: &str = "digest";
const DIGEST_PREFIX: &str = "fnv1a64:";

/// 64-bit FNV-1a hash (Fowler, Noll & Vo; IETF draft-eastlake-fnv): offset basis
/// `0xcbf29ce484222325`, prime `0x100000001b3`. Not cryptographic: it detects accidental
/// corruption and hand edits, which is what a checkpoint needs.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The digest of a checkpoint's JSON value without its `digest` field: FNV-1a over the
/// compact serialisation of the value (keys in the map's canonical order), as
/// `"fnv1a64:<16 hex digits>"`.
pub fn content_digest(value: &serde_json::Value) -> String {
    let mut value = value.clone();
    if let Some(map) = value.as_object_mut() {
        map.remove(DIGEST_FIELD);
    }
    let bytes = serde_json::to_vec(&value).unwrap_or_default();
    format!("{DIGEST_PREFIX}{:016x}", fnv1a64(&bytes))
}

/// Checks the stored digest of a parsed checkpoint against its content.
pub(crate) fn check_digest(value: &serde_json::Value) -> Result<(), OptimError> {
    let stored = value.get(DIGEST_FIELD).and_then(|d| d.as_str());
    let Some(stored) = stored else {
        return Err(mismatch(
            "it has no integrity digest (it was not written by this version, or was edited)",
        ));
    };
    let now = content_digest(value);
    if stored != now {
        return Err(mismatch(format!(
            "its integrity digest {} does not match its content ({now}): the file was edited \
             or corrupted",
            shorten(stored)
        )));
    }
    Ok(())
}

fn mismatch(reason: impl Into<String>) -> OptimError {
    OptimError::CheckpointMismatch(reason.into())
}

/// Cuts a text to at most 60 characters with an ellipsis, so that an error never echoes a
/// huge value. The same rule as `hiirs_config::shorten`, written here because the
/// optimiser is generic and depends on no crate of the study's domain (and the config crate
/// must not depend on the optimiser); the two agree character for character.
pub(crate) fn shorten(text: &str) -> String {
    const MAX: usize = 60;
    if text.chars().count() <= MAX {
        text.to_string()
    } else {
        let cut: String = text.chars().take(MAX - 1).collect();
        format!("{cut}…")
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Checks the shape of a stored population against a problem's signature: the expected
/// size (when known), every design's dimension and place inside the bounds, every
/// objective and constraint vector's length, finite values, and a violation equal (bitwise)
/// to the one computed from the constraints.
pub fn check_population(
    population: &[Individual],
    expected_size: Option<usize>,
    problem: &ProblemSignature,
) -> Result<(), OptimError> {
    if population.is_empty() {
        return Err(mismatch("the stored population is empty"));
    }
    if let Some(n) = expected_size {
        if population.len() != n {
            return Err(mismatch(format!(
                "the stored population has {} members, the settings say {n}",
                population.len()
            )));
        }
    }
    for (i, ind) in population.iter().enumerate() {
        check_individual(i, ind, problem)?;
    }
    Ok(())
}

fn check_individual(i: usize, ind: &Individual, p: &ProblemSignature) -> Result<(), OptimError> {
    let lengths = [
        ("variables", ind.x.len(), p.num_variables),
        ("objectives", ind.objectives.len(), p.num_objectives),
        ("constraints", ind.constraints.len(), p.num_constraints),
    ];
    for (what, got, want) in lengths {
        if got != want {
            return Err(mismatch(format!(
                "population entry {i} has {got} {what}, the problem has {want}"
            )));
        }
    }
    if !(all_finite(&ind.x) && all_finite(&ind.objectives) && all_finite(&ind.constraints)) {
        return Err(mismatch(format!(
            "population entry {i} holds a non-finite value"
        )));
    }
    let inside = ind
        .x
        .iter()
        .zip(p.lower.iter().zip(&p.upper))
        .position(|(&v, (&lo, &hi))| !(v >= lo && v <= hi));
    if let Some(j) = inside {
        return Err(mismatch(format!(
            "population entry {i}: variable {j} = {} lies outside its bounds [{}, {}]",
            ind.x[j], p.lower[j], p.upper[j]
        )));
    }
    let violation: f64 = ind.constraints.iter().map(|g| g.max(0.0)).sum();
    if violation.to_bits() != ind.violation.to_bits() {
        return Err(mismatch(format!(
            "population entry {i}: its violation {} does not follow from its constraints ({violation})",
            ind.violation
        )));
    }
    Ok(())
}

/// Re-evaluates every stored design on `problem` (in parallel) and compares the objectives
/// and constraints bit for bit with the stored ones: a checkpoint of another problem, or
/// with an edited evaluation, is refused naming the first entry that differs. The caller
/// with an expensive problem may skip this (see
/// [`Verification`](crate::executor::Verification)).
pub fn reevaluate_population<P: Problem>(
    problem: &P,
    population: &[Individual],
) -> Result<(), OptimError> {
    let designs = population.iter().map(|i| i.x.clone()).collect();
    let now = evaluate_designs(problem, designs).map_err(|e| {
        mismatch(format!(
            "a stored design no longer evaluates: {}",
            shorten(&e.to_string())
        ))
    })?;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (i, (a, b)) in now.iter().zip(population).enumerate() {
        if bits(&a.objectives) != bits(&b.objectives)
            || bits(&a.constraints) != bits(&b.constraints)
        {
            return Err(mismatch(format!(
                "population entry {i} evaluates to objectives {} but the checkpoint stores {}",
                shorten(&format!("{:?}", a.objectives)),
                shorten(&format!("{:?}", b.objectives)),
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // Test vectors from the FNV reference code (Landon Curt Noll, test_fnv.c).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn shorten_cuts_long_text_only() {
        assert_eq!(shorten("short"), "short");
        let long = "x".repeat(1000);
        let cut = shorten(&long);
        assert_eq!(cut.chars().count(), 60);
        assert!(cut.ends_with('…'));
    }
}
