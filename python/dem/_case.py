"""One sweep case in its own process: python -m dem._case SCENE.toml OUT_DIR [--threads N] [--backend B].
Exit 0 when the run ends; 2 for a scene error; 1 for any other failure (message on stderr)."""
import argparse
import sys


def main():
    ap = argparse.ArgumentParser(prog="python -m dem._case")
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--backend", default=None)
    a = ap.parse_args()
    import dem
    try:
        with dem.Simulation(dem.Scene.from_toml(a.scene), out_dir=a.out, force=True, backend=a.backend,
                            threads=a.threads) as sim:
            sim.run()
    except dem.SceneError as e:
        print("dem: error: %s" % e, file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001  (the sweep records the message)
        print("dem: error: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
