//! The resolved scene as a scene file: every key with its value, and as a comment its unit
//! and the range validation enforces (recorded from the validation itself, so the two agree).

use std::collections::BTreeMap;

use super::ValidScene;
use crate::params::record_ranges;

/// The unit of every numeric key (dotted), `1` for a dimensionless number, `count` for an
/// integer count. A key missing here fails `every_number_has_a_unit`.
const UNITS: &[(&str, &str)] = &[
    ("objects.height_mean", "m"),
    ("objects.height_std", "m"),
    ("objects.offset_std", "m"),
    ("objects.density", "kg/m³"),
    ("objects.albedo_range", "1"),
    ("objects.mix.cube", "1 (relative weight)"),
    ("objects.mix.triangle", "1 (relative weight)"),
    ("objects.mix.cylinder", "1 (relative weight)"),
    ("objects.cube.side_mean", "m"),
    ("objects.cube.side_std", "m"),
    ("objects.cube.aspect_std", "1"),
    ("objects.cube.angle_std_deg", "deg"),
    ("objects.triangle.side_mean", "m"),
    ("objects.triangle.side_std", "m"),
    ("objects.triangle.min_angle_deg", "deg"),
    ("objects.triangle.max_angle_deg", "deg"),
    ("objects.cylinder.radius_mean", "m"),
    ("objects.cylinder.radius_std", "m"),
    ("objects.mix.rectangle", "1 (relative weight)"),
    ("objects.mix.polygon", "1 (relative weight)"),
    ("objects.mix.irregular", "1 (relative weight)"),
    ("objects.rectangle.short_side_mean", "m"),
    ("objects.rectangle.short_side_std", "m"),
    ("objects.rectangle.aspect_range", "1"),
    ("objects.polygon.sides_range", "count"),
    ("objects.polygon.circumradius_mean", "m"),
    ("objects.polygon.circumradius_std", "m"),
    ("objects.irregular.vertices_range", "count"),
    ("objects.irregular.radius_mean", "m"),
    ("objects.irregular.radius_std", "m"),
    ("objects.irregular.min_angle_deg", "deg"),
    ("objects.irregular.min_edge", "m"),
    ("objects.mix.mesh", "1 (relative weight)"),
    ("objects.mesh_size", "m"),
    ("hand.fingertip_friction", "1"),
    ("hand.noise_position", "m"),
    ("hand.noise_normal_deg", "deg"),
    ("hand.noise_force", "1 (relative)"),
    ("hand.touch_force", "N"),
    ("hand.travel_limit", "m"),
    ("hand.approach_speed", "m/s"),
    ("hand.move_speed", "m/s"),
    ("hand.slowdown_distance", "m"),
    ("hand.preshape_speed", "m/s"),
    ("hand.joint_speed", "rad/s"),
    ("hand.arm_turn_rate", "rad/s"),
    ("hand.settle_time", "s"),
    ("hand.probe_retract", "m"),
    ("hand.motor_stiffness", "N·m/rad"),
    ("hand.press_stiffness", "N·m/rad"),
    ("hand.motor_damping", "N·m·s/rad"),
    ("hand.motor_max_torque", "N·m"),
    ("hand.dt", "s"),
    ("hand.solver_iterations", "count"),
    ("hand.search_solver_iterations", "count"),
    ("hand.internal_pgs_iterations", "count"),
    ("hand.contact_frequency", "Hz"),
    ("hand.contact_damping_ratio", "1"),
    ("hand.static_contact_frequency", "Hz"),
    ("hand.max_approach_time", "s"),
    ("hand.hold_force", "N"),
    ("hand.palm_clearance", "m"),
    ("hand.lift_height", "m"),
    ("hand.squeeze_time", "s"),
    ("hand.lift_time", "s"),
    ("hand.hold_time", "s"),
    ("hand.grip_tangential_stiffness", "N/m"),
    ("hand.grip_tangential_damping", "N·s/m"),
    ("hand.grip_free_stiffness", "N/m"),
    ("hand.grip_motor_stiffness", "N·m/rad"),
    ("hand.grip_motor_damping", "N·m·s/rad"),
    ("hand.max_slip", "m"),
    ("hand.max_sliding_speed", "m/s"),
    ("hand.max_lift_rotation_deg", "degrees"),
    ("hand.spin_patch_radius", "m"),
    ("arm.open_radius", "m"),
    ("arm.grip_force", "N"),
    ("controller.epsilon_tol", "1"),
    ("controller.alpha", "1"),
    ("controller.d_min", "m"),
    ("controller.d_max", "m"),
    ("controller.max_probes", "count"),
    ("controller.length_floor", "m"),
    ("controller.curvature_scale", "1"),
    ("controller.curvature_min", "m"),
    ("controller.convergence_fraction", "1"),
    ("controller.stall_probes", "count"),
    ("controller.curvature_patience", "count"),
    ("controller.mu0_residual_tol", "1"),
    ("controller.reapproach_attempts", "count"),
    ("render.width", "px"),
    ("render.height", "px"),
    ("render.noise_sigma", "1 (intensity)"),
    ("render.light_azimuth_deg", "deg"),
    ("render.light_elevation_deg", "deg"),
    ("render.table_extent_m", "m"),
    ("render.camera_height_m", "m"),
    ("render.supersample", "count (per axis)"),
    ("render.blur_sigma", "px"),
    ("render.ambient", "1"),
    ("render.light_intensity", "1"),
    ("render.table_albedo", "1"),
    ("render.texture_amplitude", "1"),
    ("render.texture_scale_m", "m"),
    ("render.area_light_radius_deg", "deg"),
    ("render.area_light_samples", "count"),
    ("vision.sigma_0", "px"),
    ("vision.max_sigma_fraction", "1 (of the image size)"),
    ("vision.edgel_threshold", "1"),
    ("vision.edgel_noise_factor", "1"),
    ("vision.blob_threshold", "1"),
    ("vision.corner_threshold", "1"),
    ("vision.min_contrast", "1 (intensity)"),
    ("vision.max_edgels", "count"),
    ("vision.max_texels", "count"),
    ("vision.border_margin", "px"),
    ("vision.compound_radius", "px"),
    ("vision.compound_min_distance", "px"),
    ("vision.texel_probability", "1"),
    ("vision.max_primitives", "count"),
    ("learner.t_delta_theta_start_deg", "deg"),
    ("learner.t_delta_theta_end_deg", "deg"),
    ("learner.t_delta_theta_tau", "episodes"),
    ("learner.k_max", "count"),
    ("learner.restarts", "count"),
    ("learner.kappa_max", "1"),
    ("learner.min_component_points", "count (points)"),
    ("learner.ksd_confidence", "1"),
    ("learner.instance_cap", "count"),
    ("learner.occurrence_cap", "count"),
    ("learner.feature_cap", "count"),
    ("learner.prune_period", "episodes"),
    ("learner.prune_min_age", "episodes, or class grasps with feature_age = \"class_grasps\""),
    ("learner.prune_min_ksd", "1"),
    ("learner.mu0_poor", "1 (friction coefficient)"),
    ("learner.mu0_good", "1 (friction coefficient)"),
    ("learner.quality_neighbours", "count"),
    ("learner.absent_prior_grasps", "count (pseudo-grasps)"),
    ("learner.explore_start", "1 (probability)"),
    ("learner.explore_end", "1 (probability)"),
    ("learner.explore_tau", "episodes"),
    ("learner.reselect_growth", "1 (factor)"),
    ("learner.mode_half_window_deg", "deg"),
    ("learner.warm_iterations", "count"),
    ("learner.reselect_below", "count (points)"),
    ("metrics.exhaustive_azimuths", "count"),
    ("metrics.good_mu0", "1 (friction coefficient)"),
    ("metrics.long_probes", "count"),
    ("metrics.max_object_shift", "m"),
    ("metrics.curve_window", "episodes"),
    ("reach.views", "count"),
    ("reach.camera_elevation_deg", "deg"),
    ("reach.camera_distance_m", "m"),
    ("reach.camera_azimuth_deg", "deg"),
    ("reach.camera_target_height_m", "m"),
    ("reach.focal_px", "px"),
    ("reach.pose_sigma_mm", "mm"),
    ("reach.pose_sigma_deg", "deg"),
    ("reach.patch_px", "px"),
    ("reach.stride_px", "px"),
    ("reach.train_objects", "count"),
    ("reach.check_objects", "count"),
    ("reach.train_varied_fraction", "1 (fraction)"),
    ("reach.train_light_elevation_deg", "deg"),
    ("reach.train_noise_sigma", "1 (intensity)"),
    ("reach.negatives_per_view", "count"),
    ("reach.ridge", "1 (per unit of example weight)"),
    ("reach.max_iterations", "count"),
    ("reach.grid_half_width_m", "m"),
    ("reach.grid_top_m", "m"),
    ("reach.grid_step_mm", "mm"),
    ("reach.top_margin_mm", "mm"),
];

/// The comment of `key` whose value is `value`: its unit and its range (or its choices).
fn comment(key: &str, value: &toml::Value, ranges: &BTreeMap<String, Vec<String>>) -> Option<String> {
    let unit = UNITS.iter().find(|(k, _)| *k == key).map(|(_, u)| *u);
    let range = match value {
        toml::Value::Boolean(_) => Some("true or false".to_string()),
        toml::Value::String(_) => key.strip_prefix("learner.").and_then(|k| {
            crate::learn::modes::CHOICES.iter().find(|(c, _)| *c == k).map(|(_, v)| format!("one of {}", v.join(", ")))
        }),
        _ => ranges.get(key).map(|r| r.join(", ")),
    };
    match (unit, range) {
        (None, None) => None,
        (Some(u), None) => Some(format!("# {u}")),
        (None, Some(r)) => Some(format!("# {r}")),
        (Some(u), Some(r)) => Some(format!("# {u}; {r}")),
    }
}

/// The checked ranges by key; an element's range (`albedo_range[1]`) is listed under its
/// array's key with its index.
fn ranges(scene: &ValidScene) -> BTreeMap<String, Vec<String>> {
    let (_, recorded) = record_ranges(|| scene.validate());
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (key, range) in recorded {
        match key.split_once('[') {
            Some((array, index)) => out.entry(array.to_string()).or_default().push(format!("[{index} {range}")),
            None => out.entry(key).or_default().push(range),
        }
    }
    out
}

/// The scene as TOML with every key, its value and, as a comment after it, its unit and
/// range; itself a valid scene file that reproduces the same runs.
pub fn annotated(scene: &ValidScene) -> String {
    let text = toml::to_string(scene.scene()).expect("a scene is plain data");
    let ranges = ranges(scene);
    let mut section = String::new();
    let mut out = String::from(
        "# The resolved scene: every key with its value, unit and the range it must lie in\n\
         # (SI units; keys ending in _deg are in degrees; `count` is an integer count). Each key\n\
         # is documented on its field in src/<module>/. Use this file as --scene to reproduce\n\
         # the same runs.\n\n",
    );
    for line in text.lines() {
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = format!("{name}.");
        }
        let parsed = line
            .split_once(" = ")
            .and_then(|(k, v)| Some((k, toml::from_str::<toml::Table>(&format!("v = {v}")).ok()?)));
        match parsed.and_then(|(k, t)| comment(&format!("{section}{k}"), &t["v"], &ranges)) {
            Some(c) => out.push_str(&format!("{line}  {c}\n")),
            None => out.push_str(&format!("{line}\n")),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{schema_table, Scene};

    fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
        for (k, v) in t {
            match v {
                toml::Value::Table(s) => leaves(s, &format!("{prefix}{k}."), out),
                _ => out.push((format!("{prefix}{k}"), v.clone())),
            }
        }
    }

    #[test]
    fn every_number_has_a_unit_and_a_range_and_every_unit_a_key() {
        let mut keys = Vec::new();
        leaves(&schema_table(), "", &mut keys);
        let scene = Scene::default().check().unwrap();
        let ranges = ranges(&scene);
        for (key, value) in &keys {
            let list_of_paths = crate::scene::shape::VARIABLE_LISTS.contains(&key.as_str());
            if (value.is_integer() || value.is_float() || value.is_array()) && !list_of_paths {
                assert!(UNITS.iter().any(|(k, _)| k == key), "{key} has no unit in UNITS");
                assert!(ranges.contains_key(key), "{key} has no range checked by its validate()");
            }
        }
        for (k, _) in UNITS {
            assert!(keys.iter().any(|(key, _)| key == k), "UNITS lists {k}, which is no scene key");
        }
    }

    #[test]
    fn the_annotated_scene_is_a_scene_file_of_the_same_scene() {
        let scene = Scene::default().check().unwrap();
        let text = annotated(&scene);
        assert!(text.contains("height_mean = 0.05  # m; [0.02, 0.09]"), "{text}");
        assert!(text.contains("class_choice = \"local_poor_rate\"  # one of local_poor_rate,"), "{text}");
        let back = crate::scene::load_str(&text, "printed.toml", &[]).unwrap();
        assert_eq!(back, scene);
    }
}
