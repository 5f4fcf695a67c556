//! Argument values clap parses with a message naming what is allowed.

/// `--elements`: a whole number (its range is checked with the scene's).
pub fn element_count(text: &str) -> Result<usize, String> {
    text.trim().parse().map_err(|_| {
        format!(
            "allowed: a whole number of elements from {} to {}",
            elastocap_model::scene::MIN_ELEMENTS,
            elastocap_model::scene::MAX_ELEMENTS
        )
    })
}
