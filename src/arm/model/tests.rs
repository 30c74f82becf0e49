use super::*;

#[test]
fn builds_with_defaults() {
    let arm = FlexibleArm::new(ArmConfig::default()).expect("defaults");
    let o = arm.outputs(arm.static_force());
    println!("{o:?}");
}
