import { defineConfig } from 'vite';

// Relative asset paths: the built folder is served by nomo-view from any URL and opened from any place.
export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, sourcemap: false, chunkSizeWarningLimit: 1200 },
  logLevel: 'warn',
});
