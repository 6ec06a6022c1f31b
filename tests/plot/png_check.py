"""What the plot tests ask of a PNG a program wrote: it exists, is a PNG, is not tiny, and is not blank."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def assert_drawn(test, png):
    test.assertTrue(png.is_file(), png)
    test.assertEqual(png.read_bytes()[:8], PNG_SIGNATURE, png)
    image = matplotlib.image.imread(png)
    test.assertGreaterEqual(min(image.shape[:2]), 200, png)
    # Not a blank canvas: it has more than a handful of colours.
    colours = np.unique(image.reshape(-1, image.shape[2]), axis=0)
    test.assertGreater(len(colours), 10, png)
