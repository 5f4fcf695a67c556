//! The built-in default scene (issue #2).

/// The built-in default scene as a scene file.
pub const DEFAULT_SCENE_TOML: &str = r#"kind = "sessile"

[drop]
volume = 0.05

[membrane]
pretension = 1.5
material = "i2"

[surface]
gamma_sv = 0.5
young_angle_deg = 75

[gravity]
omega2 = 10.0

[mesh]
elements = 400
"#;
