/// <reference types="vite/client" />
declare const __PANTIN_VERSION__: string;
