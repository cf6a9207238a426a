fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/ghost.urdf" with fixed_base;
        surface floor at (0.0, 0.0, 0.0) friction 0.8;
        surface shelf at (0.5, 0.0, 0.4) friction 0.8 extent (0.3, 0.3, 0.05);
        obstacle shelf at (0.4, 0.0, 0.2) size (0.1, 0.1, 0.1);
        obstacle wall at (0.4, 0.0, 0.2) size (0.1, 0.1, 0.1);
        obstacle wall at (0.4, 0.0, 0.2) size (0.1, 0.0, 1.0);
        collision ghost: sphere(0.05);
        collision bsae: sphere(0.05);
        collision base: capsule(-0.02, 0.1) at (0.0, 0.0, 0.1);
        collision j1: box(0.1, 0.1, 0.1);
        phase move: 1.0 s, 4 intervals, contacts [];
        avoid arm with wall min 0.02;
        avoid base with floor min 0.02;
        avoid base with wal min 0.02;
        avoid base with wall min -0.01 during [mvoe];
        avoid self min -0.5 pairs [(base, arm)] except [(base, ghst)];
    };
}
