"""`import hedcut` end to end: arrays in and out, the keywords checked by the option
table, the shapes, a clip with a progress callable. Exits 77 (CTest SKIP) when no GPU
context can be made.

    test_hedcut.py MODULE_DIR CLIPS_DIR HEDCUT OUT_DIR
"""
import os
import subprocess
import sys
import threading
import unittest

MODULE_DIR, CLIPS, HEDCUT, OUT = sys.argv[1:5]
del sys.argv[1:5]
sys.path.insert(0, MODULE_DIR)

import numpy as np  # noqa: E402

import hedcut  # noqa: E402


class Hedcut(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.still = os.path.join(OUT, "chelsea.png")
        subprocess.run([HEDCUT, os.path.join(CLIPS, "chelsea.png"), "-o", cls.still, "-y",
                        "--loglevel", "warning"], check=True)
        # PNG is lossless: the CLI's output read back is what it drew.
        cls.expected = hedcut.imread(cls.still)[..., 0]
        cls.photo = hedcut.imread(os.path.join(CLIPS, "chelsea.png"))

    def test_stylize_matches_the_command_line(self):
        out = hedcut.stylize(self.photo)
        self.assertEqual(out.dtype, np.uint8)
        self.assertEqual(out.shape, self.photo.shape[:2])
        self.assertTrue(np.array_equal(out, self.expected), "the array differs from the CLI's PNG")

    def test_stylizer_keeps_its_context_and_options(self):
        s = hedcut.Stylizer(spacing=8, smax_rel=0.4)
        a = s.stylize(self.photo)
        b = s.stylize(self.photo)
        self.assertTrue(np.array_equal(a, b), "the same picture twice gives the same hedcut")
        self.assertFalse(np.array_equal(a, self.expected), "spacing=8 changes the picture")
        self.assertIn("(", s.renderer)
        subprocess.run([HEDCUT, os.path.join(CLIPS, "chelsea.png"), "-o", os.path.join(OUT, "d8.png"), "-y",
                        "-d", "8", "--smax-rel", "0.4", "--loglevel", "warning"], check=True)
        self.assertTrue(np.array_equal(a, hedcut.imread(os.path.join(OUT, "d8.png"))[..., 0]),
                        "keywords mean what their options mean")

    def test_inputs_gray_rgba_float(self):
        gray = self.photo.mean(axis=2).astype(np.uint8)
        self.assertEqual(hedcut.stylize(gray).shape, gray.shape)
        rgba = np.dstack([self.photo, np.full(gray.shape, 255, np.uint8)])
        self.assertTrue(np.array_equal(hedcut.stylize(rgba), self.expected), "opaque RGBA is RGB")
        # Half transparent: flattened onto white as the CLI reads such a file.
        half = rgba.copy()
        half[:, : half.shape[1] // 2, 3] = 96
        path = os.path.join(OUT, "half.png")
        hedcut.imwrite(path, half)
        subprocess.run([HEDCUT, path, "-o", os.path.join(OUT, "half-cli.png"), "-y", "--loglevel", "error"], check=True)
        self.assertTrue(np.array_equal(hedcut.stylize(half), hedcut.imread(os.path.join(OUT, "half-cli.png"))[..., 0]),
                        "a transparent array is flattened as a transparent file is")
        f = self.photo.astype(np.float32) / 255.0
        self.assertLess(np.abs(hedcut.stylize(f).astype(int) - self.expected.astype(int)).mean(), 2.0)

    def test_colours_and_no_paper(self):
        out = hedcut.stylize(self.photo, ink="sepia", paper="cream")
        self.assertEqual(out.shape, self.photo.shape[:2] + (3,))
        self.assertTrue((out.reshape(-1, 3) == [0xf5, 0xec, 0xd7]).all(axis=1).any(), "the paper is cream, RGB")
        clear = hedcut.stylize(self.photo, paper="none")
        self.assertEqual(clear.shape[2], 4)
        self.assertTrue((clear[..., 3] == 0).any())

    def test_bad_keywords(self):
        with self.assertRaisesRegex(ValueError, "did you mean 'spacing'"):
            hedcut.stylize(self.photo, spaceing=8)
        with self.assertRaisesRegex(ValueError, "'spacing'.*not in range"):
            hedcut.stylize(self.photo, spacing=1)
        with self.assertRaisesRegex(ValueError, "'crf' is for video only"):
            hedcut.stylize(self.photo, crf=20)
        with self.assertRaisesRegex(ValueError, "'pen_width' is for SVG, PDF only"):
            hedcut.stylize(self.photo, pen_width="0.3mm")
        with self.assertRaisesRegex(ValueError, "smax_rel"):
            hedcut.stylize(self.photo, smax_rel=float("nan"))
        with self.assertRaisesRegex(ValueError, "no option 'output'"):
            hedcut.stylize(self.photo, output="x.png")
        with self.assertRaises(TypeError):
            hedcut.stylize(self.photo, no_lines="yes")
        with self.assertRaises(TypeError):
            hedcut.stylize(self.photo.astype(np.int16))
        with self.assertRaisesRegex(ValueError, "channels"):
            hedcut.stylize(np.zeros((8, 8, 2), np.uint8))

    def test_svg_and_shapes(self):
        svg = hedcut.to_svg(self.photo)
        self.assertTrue(svg.startswith("<?xml") and "inkscape:label=\"1-dots\"" in svg)
        subprocess.run([HEDCUT, os.path.join(CLIPS, "chelsea.png"), "-o", os.path.join(OUT, "a.svg"), "-y",
                        "--loglevel", "warning"], check=True)
        with open(os.path.join(OUT, "a.svg")) as f:
            self.assertEqual(svg, f.read(), "the SVG is the CLI's")
        plain = hedcut.to_svg(self.photo, shapes=True)
        self.assertEqual([len(p) for p in plain["hatching"]], [len(w) for w in plain["hatching_point_widths"]])
        self.assertTrue(any(w.min() < w.max() for w in plain["hatching_point_widths"]), "a run's width varies along it")
        s = hedcut.to_svg(self.photo, shapes=True, pen_width="0.3mm", print_size="100mm")
        self.assertEqual(s["dots"].shape[1], 3)
        self.assertGreater(len(s["dots"]) + len(s["dot_strokes"]), 100)
        self.assertGreater(len(s["line_strokes"]), 0, "a pen draws centrelines")
        self.assertEqual(s["hatching"][0].shape[1], 2)
        h, w = self.photo.shape[:2]
        xy = np.concatenate([s["dots"][:, :2]] + s["line_strokes"]) if len(s["dots"]) else np.concatenate(s["line_strokes"])
        self.assertTrue((xy >= -1).all() and (xy[:, 0] <= w + 1).all() and (xy[:, 1] <= h + 1).all())

    def test_the_gil_is_released(self):
        # Another Python thread runs while the GPU works.
        s = hedcut.Stylizer()
        ticks = []
        done = threading.Event()

        def count():
            while not done.is_set():
                ticks.append(1)
                done.wait(0.001)
        t = threading.Thread(target=count)
        t.start()
        s.stylize(self.photo)
        done.set()
        t.join()
        self.assertGreater(len(ticks), 5)

    def test_stylizers_outlive_each_other(self):
        a = hedcut.Stylizer()
        first = a.stylize(self.photo)
        hedcut.stylize(self.photo, spacing=8)  # a Stylizer made and ended
        self.assertTrue(np.array_equal(a.stylize(self.photo), first))

    def test_other_thread_is_refused(self):
        s = hedcut.Stylizer()
        errors = []
        t = threading.Thread(target=lambda: errors.append(self._try(s)))
        t.start()
        t.join()
        self.assertIn("thread", errors[0])

    @staticmethod
    def _try(s):
        try:
            s.stylize(np.zeros((32, 32), np.uint8))
            return ""
        except RuntimeError as e:
            return str(e)

    def test_convert_video(self):
        dst = os.path.join(OUT, "city.mp4")
        if os.path.exists(dst):
            os.remove(dst)
        seen = []
        r = hedcut.convert_video(os.path.join(CLIPS, "city.mp4"), dst, progress=lambda d, t: seen.append((d, t)),
                                 frames=3, no_audio=True)
        self.assertEqual(r["frames_written"], 3)
        self.assertEqual([d for d, _ in seen], [1, 2, 3])
        self.assertTrue(os.path.getsize(dst) > 0)
        with self.assertRaises(OSError) as e:
            hedcut.convert_video(os.path.join(CLIPS, "city.mp4"), dst, frames=1)
        self.assertEqual(e.exception.filename, dst)
        with self.assertRaises(OSError) as e:
            hedcut.convert_video(os.path.join(OUT, "missing.mp4"), os.path.join(OUT, "m.mp4"))
        self.assertEqual(e.exception.filename, os.path.join(OUT, "missing.mp4"))
        r = hedcut.convert_video(os.path.join(CLIPS, "city.mp4"), os.path.join(OUT, "small.mp4"), overwrite=True,
                                 duration=0.2, width=160)
        self.assertEqual(r["frames_written"], 5, "duration=0.2 at 25 fps")
        with self.assertRaisesRegex(ValueError, "'gpu_tile' is for stills only"):
            hedcut.convert_video(os.path.join(CLIPS, "city.mp4"), os.path.join(OUT, "t.mp4"), gpu_tile=128)

    def test_progress_that_raises_stops_the_clip(self):
        dst = os.path.join(OUT, "stopped.mp4")

        def stop(done, total):
            if done == 2:
                raise KeyError("enough")
        with self.assertRaises(KeyError):
            hedcut.convert_video(os.path.join(CLIPS, "city.mp4"), dst, progress=stop, overwrite=True)
        self.assertTrue(os.path.exists(dst), "the frames done are kept")
        again = hedcut.convert_video(dst, os.path.join(OUT, "again.mp4"), overwrite=True, cold=True)
        self.assertTrue(2 <= again["frames_written"] <= 2 + 6, "... playable, the frames done and those in flight")
        self.assertFalse(any(n.startswith(".stopped") or "tmp-" in n for n in os.listdir(OUT)))

    def test_named_look(self):
        subprocess.run([HEDCUT, os.path.join(CLIPS, "chelsea.png"), "-o", os.path.join(OUT, "news.png"), "-y",
                        "--preset", "newspaper", "--loglevel", "warning"], check=True)
        self.assertTrue(np.array_equal(hedcut.stylize(self.photo, preset="newspaper"),
                                       hedcut.imread(os.path.join(OUT, "news.png"))[..., 0]))
        with self.assertRaisesRegex(ValueError, "did you mean newspaper"):
            hedcut.stylize(self.photo, preset="newspapr")

    def test_dark_picture_warns(self):
        dark = (self.photo.astype(np.float32) * 0.15).astype(np.uint8)
        with self.assertWarnsRegex(UserWarning, "auto_levels=True"):
            hedcut.stylize(dark)
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            hedcut.stylize(dark, auto_levels=True)
            hedcut.stylize(self.photo)

    def test_imread_imwrite(self):
        self.assertEqual(self.photo.shape[2], 3)
        path = os.path.join(OUT, "round.png")
        hedcut.imwrite(path, self.photo)
        self.assertTrue(np.array_equal(hedcut.imread(path), self.photo))
        # A resolution given is recorded (PNG pHYs: pixels a metre, unit 1).
        hedcut.imwrite(path, self.photo, dpi=254)
        data = open(path, "rb").read()
        at = data.find(b"pHYs")
        self.assertGreater(at, 0)
        self.assertEqual(int.from_bytes(data[at + 4:at + 8], "big"), 10000)
        self.assertEqual(data[at + 12], 1)
        # TIFF for print: the same pixels back, little-endian, its resolution given.
        tif = os.path.join(OUT, "round.tif")
        hedcut.imwrite(tif, self.photo, dpi=300)
        self.assertEqual(open(tif, "rb").read(4), b"II*\0")
        self.assertTrue(np.array_equal(hedcut.imread(tif), self.photo))
        with self.assertRaises(ValueError):
            hedcut.imwrite(path, self.photo, dpi=-1)
        with self.assertRaises(OSError) as e:
            hedcut.imread(os.path.join(OUT, "none.png"))
        self.assertEqual(e.exception.filename, os.path.join(OUT, "none.png"))

    def test_options_table(self):
        t = hedcut.options()
        self.assertIn("smax_rel", t)
        self.assertEqual(t["crf"]["applies_to"], "video")
        self.assertNotIn("output", t)


if __name__ == "__main__":
    probe = subprocess.run([HEDCUT, "--gpu-info"], capture_output=True, text=True)
    if probe.returncode != 0:
        print("SKIP:", probe.stderr.strip())
        sys.exit(77)
    os.makedirs(OUT, exist_ok=True)
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
