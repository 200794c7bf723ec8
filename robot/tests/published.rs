//! The published robot (`robot/robots/iiwa14-rg2-published`): it loads through its profile with
//! Drake's limits and OnRobot's masses, its RG2 joints follow `finger_joint`, every mesh is a
//! vendored file and every vendored file is used, its kinematics match the primitive model's at
//! the flange, its TCP sits between the pads; the convex parts of its meshes are cached on disk
//! (a second load computes nothing, a damaged entry is recomputed), a missing mesh fails
//! with its URI, and a follower written with limits 0..0 moves as its mimic says in the
//! multibody.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use robot::collision_cache::{CacheOutcome, CollisionCache};
use robot::convex_parts::{Approximation, VhacdSettings};
use robot::package::MeshError;
use robot::profile::CollisionShape;
use robot::urdf_rs::Geometry;
use robot::{Description, LoadError, UrdfModel};

const FOLDER: &str = "robots/iiwa14-rg2-published";
const PROFILE: &str = "iiwa14-rg2-published.toml";

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(FOLDER)
}

fn load() -> Description {
    robot::load(&folder().join(PROFILE)).expect("the published robot loads")
}

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("robot-published")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Drake's iiwa 14 limits, from its URDF (rad, N m, rad/s), and its links' masses (kg).
const DRAKE_JOINTS: [(&str, f64, f64, f64, &str, f64); 7] = [
    ("iiwa_joint_1", 2.96706, 320.0, 1.4835, "iiwa_link_1", 5.76),
    ("iiwa_joint_2", 2.09440, 320.0, 1.4835, "iiwa_link_2", 6.35),
    ("iiwa_joint_3", 2.96706, 176.0, 1.7453, "iiwa_link_3", 3.5),
    ("iiwa_joint_4", 2.09440, 176.0, 1.3090, "iiwa_link_4", 3.5),
    ("iiwa_joint_5", 2.96706, 110.0, 2.2689, "iiwa_link_5", 3.5),
    ("iiwa_joint_6", 2.09440, 40.0, 2.3562, "iiwa_link_6", 1.8),
    ("iiwa_joint_7", 3.05433, 40.0, 2.3562, "iiwa_link_7", 1.2),
];
/// Drake's base link mass, kg.
const DRAKE_BASE_MASS: f64 = 5.0;
/// Rounding of the README's table.
const TABLE_TOLERANCE: f64 = 1e-4;

/// OnRobot's masses (onrobot-ros2's onrobot_rg2.urdf) on Osaka's links, kg: the base carries
/// OnRobot's base_link and body_link, each inner finger its finger base and fingertip.
const RG2_MASSES: [(&str, f64); 7] = [
    ("onrobot_rg2_base_link", 0.193452 + 0.463837),
    ("left_outer_knuckle", 0.000950),
    ("right_outer_knuckle", 0.000950),
    ("left_inner_knuckle", 0.011053),
    ("right_inner_knuckle", 0.011053),
    ("left_inner_finger", 0.011344 + 0.004351),
    ("right_inner_finger", 0.011344 + 0.004351),
];
const MASS_TOLERANCE: f64 = 1e-6;

/// The RG2's followers of `finger_joint` and their multipliers, as Osaka's URDF writes them.
const RG2_MIMICS: [(&str, f64); 5] = [
    ("left_inner_knuckle_joint", -1.0),
    ("left_inner_finger_joint", 1.0),
    ("right_outer_knuckle_joint", -1.0),
    ("right_inner_knuckle_joint", -1.0),
    ("right_inner_finger_joint", 1.0),
];

#[test]
fn the_published_robot_loads_with_drakes_limits_and_onrobots_masses() {
    let robot = load();
    let model = &robot.model;
    assert_eq!(robot.profile.name, "iiwa14-rg2-published");
    assert_eq!(robot.profile.arm_dof(), DRAKE_JOINTS.len());
    for (i, (joint, limit, effort, velocity, link, mass)) in DRAKE_JOINTS.iter().enumerate() {
        assert_eq!(&robot.profile.arm.joints[i], joint);
        let l = model
            .joint(joint)
            .and_then(|j| j.limits)
            .expect("a moving joint");
        assert!(
            (l.lower + limit).abs() < TABLE_TOLERANCE && (l.upper - limit).abs() < TABLE_TOLERANCE,
            "{joint}: {l:?}"
        );
        assert_eq!(l.effort, *effort, "{joint}");
        assert!((l.velocity - velocity).abs() < TABLE_TOLERANCE, "{joint}");
        assert_eq!(model.mass_of(&[link]).expect("link"), *mass, "{link}");
    }
    assert_eq!(
        model.mass_of(&["iiwa_link_0"]).expect("base"),
        DRAKE_BASE_MASS
    );
    for (link, mass) in RG2_MASSES {
        let got = model.mass_of(&[link]).expect("an RG2 link");
        assert!((got - mass).abs() < MASS_TOLERANCE, "{link}: {got} kg");
    }
    // No placeholder of Osaka's (0.7 kg, 0.05 kg, 1e-3 kg m^2) is left.
    for (link, _) in RG2_MASSES {
        let inertial = model
            .link(link)
            .and_then(|l| l.inertial.clone())
            .expect("mass");
        assert!(inertial.mass < 0.7 && inertial.mass != 0.05, "{link}");
        let radius_of_gyration = (inertial.inertia.trace() / inertial.mass).sqrt();
        assert!(
            radius_of_gyration < 0.1,
            "{link}: {radius_of_gyration} m is not an RG2 part's size"
        );
    }
    assert_eq!(
        robot.profile.arm.accelerations,
        [8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72]
    );
}

#[test]
fn the_rg2_joints_follow_finger_joint_within_their_limits() {
    let robot = load();
    let model = &robot.model;
    let driver = model.joint("finger_joint").expect("the driver");
    assert_eq!(robot.profile.gripper.driver, driver.name);
    assert!(driver.mimic.is_none());
    let range = driver.limits.expect("limits");
    let followers: Vec<_> = model
        .joints()
        .iter()
        .filter(|j| j.mimic.is_some())
        .collect();
    assert_eq!(followers.len(), RG2_MIMICS.len());
    for (name, multiplier) in RG2_MIMICS {
        let joint = model.joint(name).expect("a follower");
        let mimic = joint.mimic.as_ref().expect("a mimic");
        assert_eq!(mimic.joint, "finger_joint", "{name}");
        assert_eq!(
            (mimic.multiplier, mimic.offset),
            (multiplier, 0.0),
            "{name}"
        );
        // Following the driver over its whole range never runs into the follower's own limits.
        let l = joint.limits.expect("limits");
        for q in [range.lower, range.upper] {
            let follower = multiplier * q + mimic.offset;
            assert!(l.contains(follower, 1e-12), "{name} at {q}: {follower}");
        }
    }
    robot
        .profile
        .check_model(model, "published")
        .expect("the profile fits");
}

/// Every mesh filename of the URDF, visual and collision.
fn mesh_files(robot: &Description) -> Vec<PathBuf> {
    robot
        .urdf
        .links
        .iter()
        .flat_map(|l| {
            let visual = l.visual.iter().map(|v| &v.geometry);
            visual.chain(l.collision.iter().map(|c| &c.geometry))
        })
        .filter_map(|g| match g {
            Geometry::Mesh { filename, .. } => Some(PathBuf::from(filename)),
            _ => None,
        })
        .collect()
}

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> BTreeSet<PathBuf> {
    let mut found = BTreeSet::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d).expect("read_dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                pending.push(path);
            } else {
                found.insert(path.strip_prefix(dir).expect("inside").to_path_buf());
            }
        }
    }
    found
}

#[test]
fn every_mesh_is_a_vendored_file_and_every_vendored_file_is_used() {
    let robot = load();
    let root = std::fs::canonicalize(folder()).expect("folder");
    let meshes = mesh_files(&robot);
    let mut used = BTreeSet::new();
    for mesh in &meshes {
        assert!(mesh.is_absolute() && mesh.is_file(), "{}", mesh.display());
        let real = std::fs::canonicalize(mesh).expect("canonical");
        let inside = real
            .strip_prefix(&root)
            .expect("inside the vendored folder");
        used.insert(inside.to_path_buf());
        // A glTF's buffer is used with it.
        if real.extension().is_some_and(|e| e == "gltf") {
            used.insert(inside.with_extension("bin"));
        }
    }
    let collision_objs = used
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .count();
    assert_eq!(collision_objs, 8, "link_0..7.obj");
    for kept in [
        "README.md",
        PROFILE,
        "iiwa14_rg2_published.urdf",
        "iiwa_description/LICENSE.TXT",
        "iiwa_description/iiwa_stack.LICENSE.txt",
        "iiwa_description/urdf/iiwa14_mesh_collision.urdf",
        "onrobot_rg_description/LICENSE",
        "onrobot_rg_description/package.xml",
    ] {
        assert!(root.join(kept).is_file(), "{kept}");
        used.insert(PathBuf::from(kept));
    }
    let vendored = files_under(&root);
    let unused: Vec<_> = vendored.difference(&used).collect();
    assert!(unused.is_empty(), "vendored but not used: {unused:?}");
}

#[test]
fn drakes_flange_is_the_primitive_models_flange_and_the_tcp_is_2_mm_further() {
    let published = load().model;
    let primitive = UrdfModel::iiwa14_rg2().expect("primitive");
    let flange = published
        .chain("iiwa_link_0", "iiwa_link_ee_kuka")
        .expect("chain");
    let primitive_flange = primitive
        .chain(
            robot::description::BASE_LINK,
            robot::description::FLANGE_LINK,
        )
        .expect("chain");
    let tcp = published.chain("iiwa_link_0", "tcp").expect("chain");
    let home = load().profile.arm.home;
    let zero = vec![0.0; 7];
    let other = vec![0.3, -0.5, 1.0, 0.7, -1.2, 0.4, 2.0];
    let at_zero = flange.forward(&zero).expect("fk");
    assert!(
        (at_zero.translation.vector - nalgebra::Vector3::new(0.0, 0.0, 1.306)).norm() < 1e-9,
        "{at_zero:?}"
    );
    for q in [&zero, &home, &other] {
        let a = flange.forward(q).expect("fk");
        let b = primitive_flange.forward(q).expect("fk");
        assert!(
            (a.translation.vector - b.translation.vector).norm() < 1e-9,
            "{q:?}"
        );
        assert!(a.rotation.angle_to(&b.rotation) < 1e-9, "{q:?}");
        // The TCP lies on the flange's z axis, 0.2019 m out (the primitive's: 0.200 m).
        let t = a.inverse() * tcp.forward(q).expect("fk");
        assert!(
            (t.translation.vector - nalgebra::Vector3::new(0.0, 0.0, 0.2019)).norm() < 1e-9,
            "{t:?}"
        );
    }
}

/// The centre of a finger's pad in its link frame: the mesh's face farthest along +y (toward the
/// other finger), midway along its extent in x and z.
fn pad_centre(robot: &Description) -> nalgebra::Point3<f64> {
    let link = robot
        .urdf
        .links
        .iter()
        .find(|l| l.name == "left_inner_finger")
        .expect("finger");
    let Geometry::Mesh { filename, .. } = &link.collision[0].geometry else {
        panic!("a mesh");
    };
    let path = Path::new(filename);
    let bytes = robot::mesh_file::read_bytes(path).expect("read");
    let mesh = robot::mesh_file::parse(path, &bytes).expect("parse");
    let face_y = mesh.vertices.iter().map(|v| v[1]).fold(f32::MIN, f32::max);
    let face: Vec<_> = mesh
        .vertices
        .iter()
        .filter(|v| v[1] > face_y - 1e-4)
        .collect();
    let mid = |k: usize| {
        let lo = face.iter().map(|v| v[k]).fold(f32::MAX, f32::min);
        let hi = face.iter().map(|v| v[k]).fold(f32::MIN, f32::max);
        f64::from(lo + hi) / 2.0
    };
    nalgebra::Point3::new(mid(0), f64::from(face_y), mid(2))
}

/// Slack on the TCP against the pads' centre, m (the pad's 0.4 mm x offset is left out).
const TCP_TOLERANCE_M: f64 = 5e-4;

#[test]
fn the_tcp_is_midway_between_the_pads_and_the_fingers_close() {
    let robot = load();
    let model = &robot.model;
    let pad = pad_centre(&robot);
    let base = "onrobot_rg2_base_link";
    let left = model.chain(base, "left_inner_finger").expect("chain");
    let right = model.chain(base, "right_inner_finger").expect("chain");
    // Each chain is [finger_joint or its follower, inner finger joint]: set them as the mimics say.
    let pads_at = |q: f64| {
        let l = left.forward(&[q, q]).expect("fk") * pad;
        let r = right.forward(&[-q, q]).expect("fk") * pad;
        (l, r)
    };
    let (l, r) = pads_at(0.0);
    let tcp = model
        .chain(base, "tcp")
        .expect("chain")
        .forward(&[])
        .expect("fk");
    let midway = nalgebra::center(&l, &r);
    assert!(
        (tcp.translation.vector - midway.coords).norm() < TCP_TOLERANCE_M,
        "tcp {:?}, pads' centre {midway:?}",
        tcp.translation
    );
    let range = model
        .joint("finger_joint")
        .and_then(|j| j.limits)
        .expect("limits");
    let opening = |q: f64| {
        let (l, r) = pads_at(q);
        r.y - l.y
    };
    assert!(
        (opening(range.lower) - 0.104).abs() < 1e-3,
        "{}",
        opening(range.lower)
    );
    assert!(
        opening(range.upper).abs() < 2e-3,
        "{}",
        opening(range.upper)
    );
    // The profile keeps the opening this linkage reaches (OnRobot gives 110 mm).
    assert!((opening(range.lower) - robot.profile.gripper.max_opening_m).abs() < 1e-3);
}

/// The robot with every convex link made a hull: fast enough for every test but one.
fn hulls_only(mut robot: Description) -> Description {
    robot.profile.collision.default = CollisionShape::ConvexHull;
    robot.profile.collision.links.clear();
    robot
}

#[test]
fn a_second_load_reads_every_hull_from_the_cache_and_a_damaged_entry_is_recomputed() {
    let cache = CollisionCache::new(scratch("hulls"));
    let robot = hulls_only(load());
    let first = robot.convex_collision(&cache).expect("computed");
    // The 8 arm links, the RG2's base and its 6 finger links; the left and right fingers share
    // their 3 meshes, so the right's are read back from the entries the left's just wrote.
    assert_eq!(first.meshes.len(), 15);
    assert_eq!((first.computed(), first.cache_hits()), (12, 3));
    for m in &first.meshes {
        let expected = if m.link.starts_with("right_") {
            CacheOutcome::Hit
        } else {
            CacheOutcome::Computed
        };
        assert_eq!(m.outcome, expected, "{}", m.link);
        assert_eq!(m.parts.len(), 1, "{}: one hull", m.link);
        assert!(
            m.parts.shape(m.scale).is_some(),
            "{}: a rapier shape",
            m.link
        );
    }
    let second = robot.convex_collision(&cache).expect("cached");
    assert_eq!(second.cache_hits(), first.meshes.len());
    assert_eq!(second.computed(), 0);
    for (a, b) in first.meshes.iter().zip(&second.meshes) {
        assert_eq!(
            a.parts, b.parts,
            "{}: the cache gives back what was computed",
            a.link
        );
    }

    // Damage three entries: truncated, a number changed (still JSON), replaced by garbage.
    let entry = |link: &str| {
        let m = first.meshes.iter().find(|m| m.link == link).expect("link");
        let bytes = std::fs::read(&m.mesh).expect("mesh");
        cache.entry_path(&bytes, &m.approximation)
    };
    let truncated = entry("iiwa_link_3");
    let text = std::fs::read_to_string(&truncated).expect("entry");
    std::fs::write(&truncated, &text[..text.len() / 2]).expect("write");
    let edited = entry("iiwa_link_5");
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&edited).expect("entry")).expect("JSON");
    let x = &mut json["parts"]["parts"][0]["vertices"][0][0];
    *x = serde_json::json!(x.as_f64().expect("a coordinate") + 0.01);
    std::fs::write(&edited, serde_json::to_vec(&json).expect("JSON")).expect("write");
    std::fs::write(entry("left_inner_finger"), b"\x00\xffnot json").expect("write");

    let third = robot.convex_collision(&cache).expect("recomputed");
    let recomputed: BTreeSet<&str> = third
        .meshes
        .iter()
        .filter(|m| matches!(m.outcome, CacheOutcome::Recomputed { .. }))
        .map(|m| m.link.as_str())
        .collect();
    assert_eq!(
        recomputed,
        BTreeSet::from(["iiwa_link_3", "iiwa_link_5", "left_inner_finger"])
    );
    assert_eq!(third.cache_hits(), first.meshes.len() - 3);
    for (a, b) in first.meshes.iter().zip(&third.meshes) {
        assert_eq!(a.parts, b.parts, "{}", a.link);
    }
    let fourth = robot.convex_collision(&cache).expect("cached again");
    assert_eq!(
        fourth.computed(),
        0,
        "the recomputed entries were rewritten"
    );
    // No temporary file is left behind by the writes.
    let leftovers: Vec<_> = files_under(cache.dir())
        .into_iter()
        .filter(|p| p.extension().is_none_or(|e| e != "json"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_decomposition_is_cached_under_its_settings() {
    let robot = load();
    let cache = CollisionCache::new(scratch("decomposition"));
    let link = "iiwa_link_5";
    let Some(approximation @ Approximation::ConvexDecomposition(settings)) =
        robot.approximation(link)
    else {
        panic!("the profile decomposes {link}");
    };
    let mesh = folder().join("iiwa_description/meshes/iiwa14/collision/link_5.obj");
    let (parts, outcome) = cache.convex_parts(&mesh, &approximation).expect("VHACD");
    assert_eq!(outcome, CacheOutcome::Computed);
    assert!(parts.len() > 1, "{} parts", parts.len());
    assert!(parts.shape([1.0; 3]).is_some());
    let (again, outcome) = cache.convex_parts(&mesh, &approximation).expect("cached");
    assert_eq!(outcome, CacheOutcome::Hit);
    assert_eq!(again, parts);
    // Other settings are another entry, and the hull of the same mesh another still.
    let coarser = Approximation::ConvexDecomposition(VhacdSettings {
        concavity: settings.concavity * 10.0,
        ..settings
    });
    let (few, outcome) = cache.convex_parts(&mesh, &coarser).expect("VHACD");
    assert_eq!(outcome, CacheOutcome::Computed);
    assert!(
        few.len() < parts.len(),
        "{} parts, {} before",
        few.len(),
        parts.len()
    );
    let (_, outcome) = cache
        .convex_parts(&mesh, &Approximation::ConvexHull)
        .expect("hull");
    assert_eq!(outcome, CacheOutcome::Computed);
    assert_eq!(files_under(cache.dir()).len(), 3);
}

/// Copies `from` into `to`, recursively.
fn copy_folder(from: &Path, to: &Path) {
    for relative in files_under(from) {
        let target = to.join(&relative);
        std::fs::create_dir_all(target.parent().expect("parent")).expect("mkdir");
        std::fs::copy(from.join(&relative), target).expect("copy");
    }
}

#[test]
fn a_vendored_mesh_removed_fails_the_load_with_its_uri() {
    let copy = scratch("missing-mesh");
    copy_folder(&folder(), &copy);
    robot::load(&copy.join(PROFILE)).expect("the copy loads");
    std::fs::remove_file(copy.join("onrobot_rg_description/meshes/rg2/collision/inner_finger.stl"))
        .expect("remove");
    let err = robot::load(&copy.join(PROFILE)).expect_err("a mesh is missing");
    let uri = "package://onrobot_rg_description/meshes/rg2/collision/inner_finger.stl";
    match &err {
        LoadError::Mesh(MeshError::Missing { uri: named, .. }) => assert_eq!(named, uri),
        other => panic!("expected a missing mesh, got {other:?}"),
    }
    assert!(err.to_string().contains(uri), "{err}");
}

#[test]
fn a_follower_written_with_limits_0_0_moves_as_its_mimic_says_in_the_multibody() {
    use rapier3d::prelude::{PhysicsWorld, Pose, Vector};
    use robot::physics::{insert_robot, MotorGains};
    let copy = scratch("limits-0-0");
    copy_folder(&folder(), &copy);
    // As OnRobot's CAD export writes a joint that only follows.
    let urdf_path = copy.join("iiwa14_rg2_published.urdf");
    let xml = std::fs::read_to_string(&urdf_path).expect("read");
    let at = xml
        .find("<joint name=\"left_inner_finger_joint\"")
        .expect("the joint");
    let limit = at + xml[at..].find("<limit").expect("its limit");
    let end = limit + xml[limit..].find("/>").expect("closed") + 2;
    let xml = format!(
        "{}<limit effort=\"0\" lower=\"0\" upper=\"0\" velocity=\"0\"/>{}",
        &xml[..limit],
        &xml[end..]
    );
    std::fs::write(&urdf_path, xml).expect("write");
    let mut robot = robot::load(&copy.join(PROFILE)).expect("loads");
    let follower = robot.model.joint("left_inner_finger_joint").expect("joint");
    assert!(follower.mimic.as_ref().expect("mimic").limits_from_leader);
    robot
        .prepare_mesh_colliders(&CollisionCache::from_env())
        .expect("colliders");
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1.0 / 240.0;
    let mut sim =
        insert_robot(&robot, &mut world, Pose::IDENTITY, MotorGains::default()).expect("inserts");
    let home = robot.profile.arm.home.clone();
    sim.set_posture(&mut world, &home, 0.09);
    for _ in 0..240 {
        sim.set_arm_targets(&mut world, &home);
        sim.set_opening_target(&mut world, 0.02);
        world.step();
    }
    let names: Vec<&str> = sim.fingers.iter().map(|j| j.name.as_str()).collect();
    let positions = sim.gripper_joint_positions(&world);
    let at = |name: &str| positions[names.iter().position(|n| *n == name).expect("joint")];
    let (driver, follower) = (at("finger_joint"), at("left_inner_finger_joint"));
    assert!(driver > 0.3, "the driver closed to {driver} rad");
    assert!(
        (follower - driver).abs() < 0.02,
        "the follower is at {follower} rad, its mimic at {driver}"
    );
    let opening: f64 = sim.finger_positions(&world).iter().sum();
    assert!((opening - 0.02).abs() < 2e-3, "opening {opening}");
}
