//! Argument values clap parses with a message naming what is allowed.

/// `--elements`: a whole number (its range is checked with the scene's).
pub fn element_count(text: &str) -> Result<usize, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("allowed: {}", elastocap_model::scene::ALLOWED_ELEMENTS))
}
