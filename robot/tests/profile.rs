//! Robot profiles and mesh URIs: the shipped profile fits its URDF and says what the code's
//! constants say; a profile that does not fit is refused with every problem named; a
//! `package://` mesh resolves from the profile's map or the nearest package.xml, and a missing
//! one fails with its URI and the folders tried.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use robot::description::{
    ARM_JOINTS, FINGER_LINKS, GRIPPER_MAX_FORCE, GRIPPER_MAX_OPENING, IIWA14_RG2_URDF_FILE,
};
use robot::package::{MeshError, MeshResolver};
use robot::profile::CollisionShape;
use robot::{ProfileError, RobotProfile, SkillSettings, UrdfModel};

fn shipped_profile_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("robots/iiwa14-rg2-primitive/iiwa14-rg2-primitive.toml")
}

fn shipped() -> RobotProfile {
    RobotProfile::load(&shipped_profile_path()).expect("the shipped profile loads")
}

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("robot-profile")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

#[test]
fn the_shipped_profile_fits_its_urdf_and_the_codes_constants() {
    let profile = shipped();
    assert_eq!(profile.name, "iiwa14-rg2-primitive");
    assert_eq!(profile.urdf, Path::new(IIWA14_RG2_URDF_FILE));
    let model = UrdfModel::from_urdf_file(&profile.urdf).expect("the URDF beside it");
    profile
        .check_model(&model, "shipped")
        .expect("the profile fits its URDF");
    assert_eq!(profile.arm_dof(), ARM_JOINTS.len());
    assert_eq!(
        profile.arm.joints,
        ARM_JOINTS.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    );
    // The skills take the profile's home unless their settings name one.
    assert!(SkillSettings::default().home.is_empty());
    // Both iiwa profiles take Drake's acceleration limits and the same home.
    let published = RobotProfile::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("robots/iiwa14-rg2-published/iiwa14-rg2-published.toml"),
    )
    .expect("published profile");
    assert_eq!(profile.arm.accelerations, published.arm.accelerations);
    assert_eq!(profile.arm.home, published.arm.home);
    assert_eq!(
        profile.gripper.finger_links,
        FINGER_LINKS.map(String::from).to_vec()
    );
    assert_eq!(profile.gripper.max_opening_m, GRIPPER_MAX_OPENING);
    assert_eq!(profile.gripper.max_force_n, GRIPPER_MAX_FORCE);
    assert_eq!(
        profile.collision.of("iiwa_link_3"),
        CollisionShape::AsWritten
    );
}

fn edited(edit: impl Fn(&str) -> String) -> Result<RobotProfile, ProfileError> {
    let text = std::fs::read_to_string(shipped_profile_path()).expect("read");
    RobotProfile::from_toml(&edit(&text), "edited")
}

fn problems_of(result: Result<RobotProfile, ProfileError>) -> Vec<String> {
    match result {
        Err(ProfileError::Invalid { problems, .. }) => problems,
        other => panic!("expected an invalid profile, got {other:?}"),
    }
}

#[test]
fn counts_and_numbers_that_do_not_fit_are_named() {
    let problems = problems_of(edited(|t| {
        t.replace(
            "home = [0.0, 0.2, 0.0, -1.6, 0.0, 1.3416, 0.0]",
            "home = [0.0, 0.2]",
        )
        .replace("max_force_n = 40.0", "max_force_n = -1.0")
    }));
    assert!(
        problems
            .iter()
            .any(|p| p.contains("arm.home has 2 values for 7")),
        "{problems:?}"
    );
    assert!(
        problems.iter().any(|p| p.contains("gripper.max_force_n")),
        "{problems:?}"
    );
    let problems = problems_of(edited(|t| {
        t.replace("joints = [\n", "joints = [\"iiwa_joint_1\",\n")
    }));
    assert!(
        problems.iter().any(|p| p.contains("`iiwa_joint_1` twice")),
        "{problems:?}"
    );
    let unknown_key = edited(|t| t.replace("[grasp]", "[grasp]\nwidth = 3"));
    assert!(
        matches!(unknown_key, Err(ProfileError::Parse { .. })),
        "{unknown_key:?}"
    );
}

#[test]
fn a_profile_that_does_not_fit_its_urdf_names_each_mismatch() {
    let model = UrdfModel::iiwa14_rg2().expect("model");
    let mut profile = shipped();
    profile.arm.joints[2] = "elbow".to_string();
    profile.arm.home[3] = 3.0;
    profile.gripper.driver = "iiwa_joint_ee".to_string();
    profile.arm.tcp_link = "tool0".to_string();
    let problems = profile.model_problems(&model);
    for expected in [
        "no joint `elbow`",
        "arm.home: 3 for `iiwa_joint_4` is outside its limits",
        "gripper.driver: `iiwa_joint_ee` is fixed",
        "arm.tcp_link: the URDF has no link `tool0`",
    ] {
        assert!(
            problems.iter().any(|p| p.contains(expected)),
            "{expected}: {problems:?}"
        );
    }
    assert!(profile.check_model(&model, "x").is_err());
}

#[test]
fn a_profile_file_too_large_or_missing_is_refused() {
    let dir = scratch("large");
    let big = dir.join("big.toml");
    std::fs::write(
        &big,
        vec![b'#'; (robot::profile::MAX_PROFILE_BYTES + 1) as usize],
    )
    .expect("write");
    assert!(matches!(
        RobotProfile::load(&big),
        Err(ProfileError::TooLarge { .. })
    ));
    assert!(matches!(
        RobotProfile::load(&dir.join("none.toml")),
        Err(ProfileError::Read { .. })
    ));
}

/// A package folder `root/NAME` with a package.xml naming NAME and a mesh `meshes/a.stl`.
fn package(root: &Path, name: &str) -> PathBuf {
    let dir = root.join(name);
    std::fs::create_dir_all(dir.join("meshes")).expect("mkdir");
    std::fs::write(
        dir.join("package.xml"),
        format!("<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> {name} </name>\n</package>\n"),
    )
    .expect("manifest");
    std::fs::write(dir.join("meshes/a.stl"), b"solid a\nendsolid a\n").expect("mesh");
    dir
}

#[test]
fn package_uris_resolve_from_the_nearest_package_xml_or_the_map() {
    let root = scratch("packages");
    let pkg = package(&root, "gripper_description");
    let urdf_dir = pkg.join("urdf");
    std::fs::create_dir_all(&urdf_dir).expect("mkdir");
    let resolver = MeshResolver::new(&urdf_dir, BTreeMap::new());
    let found = resolver
        .resolve("package://gripper_description/meshes/a.stl")
        .expect("found through package.xml");
    assert_eq!(found, pkg.join("meshes/a.stl"));
    // Relative to the URDF, and file://.
    assert_eq!(
        resolver.resolve("../meshes/a.stl").expect("relative"),
        urdf_dir.join("../meshes/a.stl")
    );
    let absolute = pkg.join("meshes/a.stl");
    let file_uri = format!("file://{}", absolute.display());
    assert_eq!(resolver.resolve(&file_uri).expect("file://"), absolute);
    // The map wins over the search: a package named differently on disk.
    let other = package(&root, "on_disk_name");
    let mapped = MeshResolver::new(
        &urdf_dir,
        BTreeMap::from([("drake_models".to_string(), other.clone())]),
    );
    assert_eq!(
        mapped
            .resolve("package://drake_models/meshes/a.stl")
            .expect("mapped"),
        other.join("meshes/a.stl")
    );
    assert!(matches!(
        resolver.resolve("https://example.org/a.stl"),
        Err(MeshError::UnsupportedScheme { .. })
    ));
}

#[test]
fn a_missing_package_mesh_fails_with_its_uri_and_the_folders_tried() {
    let root = scratch("missing");
    let pkg = package(&root, "gripper_description");
    let resolver = MeshResolver::new(pkg.join("urdf"), BTreeMap::new());
    let uri = "package://gripper_description/meshes/missing.stl";
    let err = resolver.resolve(uri).expect_err("no such mesh");
    let text = err.to_string();
    assert!(text.contains(uri), "{text}");
    assert!(
        text.contains(&pkg.join("meshes/missing.stl").display().to_string()),
        "{text}"
    );
    let uri = "package://unknown_pkg/meshes/a.stl";
    let err = resolver.resolve(uri).expect_err("no such package");
    let text = err.to_string();
    assert!(text.contains(uri) && text.contains("unknown_pkg"), "{text}");
    assert!(
        text.contains(&pkg.join("urdf").display().to_string()),
        "{text}"
    );
    assert!(text.contains("[packages]"), "{text}");

    // A whole URDF with one missing mesh among good ones is refused, never loaded without it.
    let urdf = format!(
        r#"<robot name="r">
  <link name="a"><visual><geometry><mesh filename="package://gripper_description/meshes/a.stl"/></geometry></visual></link>
  <link name="b"><collision><geometry><mesh filename="{uri}"/></geometry></collision></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>"#
    );
    let mut robot = robot::urdf_rs::read_from_string(&urdf).expect("URDF");
    let err = resolver
        .resolve_robot(&mut robot)
        .expect_err("a mesh is missing");
    assert!(err.to_string().contains(uri), "{err}");
}

#[test]
fn resolved_meshes_are_absolute_paths_to_the_files() {
    let root = scratch("rewrite");
    let pkg = package(&root, "gripper_description");
    let resolver = MeshResolver::new(pkg.join("urdf"), BTreeMap::new());
    let urdf = r#"<robot name="r">
  <link name="a"><collision><geometry><mesh filename="package://gripper_description/meshes/a.stl"/></geometry></collision></link>
</robot>"#;
    let mut robot = robot::urdf_rs::read_from_string(urdf).expect("URDF");
    resolver.resolve_robot(&mut robot).expect("resolved");
    let robot::urdf_rs::Geometry::Mesh { filename, .. } = &robot.links[0].collision[0].geometry
    else {
        panic!("a mesh");
    };
    let path = Path::new(filename);
    assert!(path.is_absolute() && path.is_file(), "{filename}");
}
