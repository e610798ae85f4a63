"""Text-conditioned motion diffusion: the 1D UNet (``unet``), the noise schedule and samplers
(``schedule``), and the model that ties them to normalisation, training loss and guidance (``model``)."""
