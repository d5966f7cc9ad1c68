set terminal svg size 1096,900 dynamic noenhanced font 'sans,12'
set output 'beyond-curves-noisy.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set linetype 6 lc rgb '#56B4E9' dashtype 1
set linetype 7 lc rgb '#000000' dashtype 1
set linetype 8 lc rgb '#999999' dashtype 1
set linetype 9 lc rgb '#0072B2' dashtype 2
set linetype 10 lc rgb '#D55E00' dashtype 2
set linetype 11 lc rgb '#009E73' dashtype 2
set linetype 12 lc rgb '#CC79A7' dashtype 2
set linetype 13 lc rgb '#E69F00' dashtype 2
set linetype 14 lc rgb '#56B4E9' dashtype 2
set linetype 15 lc rgb '#000000' dashtype 2
set linetype 16 lc rgb '#999999' dashtype 2
set linetype 17 lc rgb '#0072B2' dashtype 3
set linetype 18 lc rgb '#D55E00' dashtype 3
set linetype 19 lc rgb '#009E73' dashtype 3
set title 'Every method on the noisy plant (noise level 0.05)'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set style fill transparent solid 0.2 noborder
plot 'beyond-curves-noisy.dat' index 0 using 1:3:4 with filledcurves lt 1 notitle, 'beyond-curves-noisy.dat' index 0 using 1:2 with lines lw 2 lt 1 title 'The paper''s FD-Rprop (Table I), the paper''s settings', \
     'beyond-curves-noisy.dat' index 1 using 1:3:4 with filledcurves lt 2 notitle, 'beyond-curves-noisy.dat' index 1 using 1:2 with lines lw 2 lt 2 title 'The paper''s VPG-Rprop (Table II), the paper''s settings; the baseline of the probability of ...', \
     'beyond-curves-noisy.dat' index 2 using 1:3:4 with filledcurves lt 3 notitle, 'beyond-curves-noisy.dat' index 2 using 1:2 with lines lw 2 lt 3 title 'The paper''s NG-GD, eNAC with gradient ascent at alpha = 0.01 (Table III) ...', \
     'beyond-curves-noisy.dat' index 3 using 1:3:4 with filledcurves lt 4 notitle, 'beyond-curves-noisy.dat' index 3 using 1:2 with lines lw 2 lt 4 title 'REINFORCE (Williams 1992) with the optimal constant baseline ...', \
     'beyond-curves-noisy.dat' index 4 using 1:3:4 with filledcurves lt 5 notitle, 'beyond-curves-noisy.dat' index 4 using 1:2 with lines lw 2 lt 5 title 'REINFORCE with the optimal constant baseline and gradient ascent, alpha tuned ...', \
     'beyond-curves-noisy.dat' index 5 using 1:3:4 with filledcurves lt 6 notitle, 'beyond-curves-noisy.dat' index 5 using 1:2 with lines lw 2 lt 6 title 'VPG (the paper''s estimator) with Adam (Kingma & Ba 2015), alpha tuned ...', \
     'beyond-curves-noisy.dat' index 6 using 1:3:4 with filledcurves lt 7 notitle, 'beyond-curves-noisy.dat' index 6 using 1:2 with lines lw 2 lt 7 title 'VPG''s vanilla gradient taken at a fixed length in the Fisher metric ...', \
     'beyond-curves-noisy.dat' index 7 using 1:3:4 with filledcurves lt 8 notitle, 'beyond-curves-noisy.dat' index 7 using 1:2 with lines lw 2 lt 8 title 'eNAC with the normalised natural step size: a step of fixed Fisher length along the ...', \
     'beyond-curves-noisy.dat' index 8 using 1:3:4 with filledcurves lt 9 notitle, 'beyond-curves-noisy.dat' index 8 using 1:2 with lines lw 2 lt 9 title 'PGPE (Sehnke et al. 2010), symmetric sampling with the paper''s reward normalisation ...', \
     'beyond-curves-noisy.dat' index 9 using 1:3:4 with filledcurves lt 10 notitle, 'beyond-curves-noisy.dat' index 9 using 1:2 with lines lw 2 lt 10 title 'ARS V1 (Mania et al. 2018), nu tuned at the ARS code''s step size 0.02 ...', \
     'beyond-curves-noisy.dat' index 10 using 1:3:4 with filledcurves lt 11 notitle, 'beyond-curves-noisy.dat' index 10 using 1:2 with lines lw 2 lt 11 title 'ARS V1-t, the top 3 of 5 directions, nu tuned (ars.noise = 3.0 here; ...', \
     'beyond-curves-noisy.dat' index 11 using 1:3:4 with filledcurves lt 12 notitle, 'beyond-curves-noisy.dat' index 11 using 1:2 with lines lw 2 lt 12 title 'ARS V2, on states normalised by their running mean and std, nu tuned ...', \
     'beyond-curves-noisy.dat' index 12 using 1:3:4 with filledcurves lt 13 notitle, 'beyond-curves-noisy.dat' index 12 using 1:2 with lines lw 2 lt 13 title 'ARS V2, on states normalised by their running mean and std ...', \
     'beyond-curves-noisy.dat' index 13 using 1:3:4 with filledcurves lt 14 notitle, 'beyond-curves-noisy.dat' index 13 using 1:2 with lines lw 2 lt 14 title 'ARS V2-t, normalised states and the top 3 of 5 directions, nu tuned ...', \
     'beyond-curves-noisy.dat' index 14 using 1:3:4 with filledcurves lt 15 notitle, 'beyond-curves-noisy.dat' index 14 using 1:2 with lines lw 2 lt 15 title 'ARS V2-t, normalised states and the top 3 of 5 directions ...', \
     'beyond-curves-noisy.dat' index 15 using 1:3:4 with filledcurves lt 16 notitle, 'beyond-curves-noisy.dat' index 15 using 1:2 with lines lw 2 lt 16 title 'CMA-ES (Hansen''s tutorial), lambda = 10 candidates per generation ...', \
     'beyond-curves-noisy.dat' index 16 using 1:3:4 with filledcurves lt 17 notitle, 'beyond-curves-noisy.dat' index 16 using 1:2 with lines lw 2 lt 17 title 'CMA-ES with common random numbers: all 10 candidates of a generation share the start state ...', \
     'beyond-curves-noisy.dat' index 17 using 1:3:4 with filledcurves lt 18 notitle, 'beyond-curves-noisy.dat' index 17 using 1:2 with lines lw 2 lt 18 title 'UH-CMA-ES (Hansen, Niederberger, Guzzella & Koumoutsakos 2009): CMA-ES whose first max(2 ...', \
     'beyond-curves-noisy.dat' index 18 using 1:3:4 with filledcurves lt 19 notitle, 'beyond-curves-noisy.dat' index 18 using 1:2 with lines lw 2 lt 19 title 'SNES (Wierstra et al. 2014) with the paper''s defaults: lambda = 4 + floor(3 ln 4) = 8 ...'
