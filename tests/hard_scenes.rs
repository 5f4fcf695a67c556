//! placeholder, filled below
#[test]
fn placeholder() {}
