fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/no_such_robot.urdf";
    };
}
