fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        options { order: 9, ne: 10, contact_tolerance: -1e-3, drift: 0.0, enclosure: grid(0), verifier_samples: 1, beta: free(0.0..) };
    };
}
